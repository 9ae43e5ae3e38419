"""Wrong catalogues, each pinned to its one-line message: found by ``pelea check`` and ``pelea run``
before any node starts, at the file and line of the slip, for both targets."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pelea_py.core.catalogue import HighToLow
from pelea_py.core.payloads import Command, Step
from pelea_py.core.usecase import UseCaseInfo
from tests.conftest import ROOT

BAD = Path(__file__).resolve().parent / "bad_catalogues"
SHIPPED = ROOT / "catalogues" / "rehabilitation"

#: case -> (which file, line, message), checked against the rehabilitation use case.
EXPECTED = {
    "bad-default": ("high_to_low", 5, "default must be identity or none, not 'identiy'"),
    "broken-placeholder": ("high_to_low", 46, "argument 'Exercise {e finished, great work {p}!' of a command of 'finish-exercise' has a brace that is not a placeholder: write {name} with a parameter's name, or {{ and }} for a brace"),
    "default-none-uncovered": ("high_to_low", 5, "default: none, but 'finish-pose' is not listed, so the robot could never perform it; add it, or say default: identity"),
    "internal-predicate": ("low_to_high", 7, "'greeted-patient' is not sensed (the model marks it internal or static), so the robot never reports it: remove it, or mark it sensed in the model"),
    "missing-reading": ("low_to_high", 7, "predicate 'detected-patient' needs a 'reading' name, like {reading: tracker/seen}"),
    "misspelled-action": ("high_to_low", 16, "'greet-patinet' is not an action of the use case (did you mean 'greet-patient'?)"),
    "misspelled-predicate": ("low_to_high", 7, "'detected-patinet' is not a predicate of the use case (did you mean 'detected-patient'?)"),
    "no-commands": ("high_to_low", 41, "action 'finish-pose' lists no command, so the robot would do nothing; give at least one"),
    "not-a-parameter": ("high_to_low", 13, "'q' is not a parameter of 'identify-patient', which takes [r, p]"),
    "parameters-in-another-order": ("high_to_low", 31, "the parameters of 'execute-pose' are in another order: the action takes [r, p, s, e], in that order; list them so, or the robot gets one object for another"),
    "restorer-with-parameters": ("high_to_low", 8, "'r' is not a parameter of 'restore-island-1', which takes []"),
    "same-reading-twice": ("low_to_high", 9, "reading 'person-tracker/in-zone' already means 'at-training-area'; one reading can mean one predicate only"),
    "too-few-parameters": ("high_to_low", 22, "'go-to-training-area' takes 3 parameter(s) [r, p, tr], the catalogue lists 2: list them all, in that order"),
    "unclosed-list": ("high_to_low", 13, "malformed YAML: a [ or { opened here is not closed (did not find expected ',' or ']'); close it, or quote the text"),
    "unknown-placeholder": ("high_to_low", 19, "placeholder {patient} in a command of 'greet-patient' names no parameter (parameters: r, p)"),
    "unknown-top-key": ("high_to_low", 6, "unknown key 'actoins' (did you mean 'actions'?) (keys: format, domain, default, actions)"),
    "wrong-arity": ("low_to_high", 9, "'patient-left' takes 1 argument(s), not 2"),
    "wrong-domain": ("high_to_low", 4, "this catalogue is for domain 'memory-game', but the use case is 'rehabilitation'; use its own catalogue or fix domain:"),
}


def _pelea(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True, timeout=120,
                          cwd=cwd)


def _folder(tmp_path: Path, case: str) -> Path:
    kind = EXPECTED[case][0]
    folder = tmp_path / "catalogue"
    folder.mkdir()
    shutil.copy(BAD / f"{case}.{kind}.yaml", folder / f"{kind}.yaml")
    return folder


def test_the_corpus_covers_every_bad_catalogue():
    assert sorted(p.name.split(".")[0] for p in BAD.glob("*.yaml")) == sorted(EXPECTED)
    assert len(EXPECTED) >= 10


@pytest.mark.parametrize("case", sorted(EXPECTED))
@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_a_wrong_catalogue_is_one_line_at_its_line(case, target, tmp_path):
    kind, line, message = EXPECTED[case]
    folder = _folder(tmp_path, case)
    result = _pelea("check", "rehabilitation", "--catalogue", str(folder), "--target", target)
    suffix = f" ({target} target)" if target == "classical" else ""
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr == f"{folder / kind}.yaml:{line}: {message}{suffix}\n"


@pytest.mark.parametrize("case", ["parameters-in-another-order", "misspelled-predicate"])
def test_pelea_run_refuses_a_wrong_catalogue_before_any_node_starts(case, tmp_path):
    kind, line, message = EXPECTED[case]
    folder = _folder(tmp_path, case)
    result = _pelea("run", "rehabilitation", "--catalogue", str(folder), "--runs-dir", str(tmp_path / "runs"))
    assert result.returncode == 2
    assert result.stderr == f"{folder / kind}.yaml:{line}: {message}\n"
    assert list((tmp_path / "runs").iterdir()) == []  # no run folder, no node


def test_a_catalogue_that_leaves_actions_to_an_unstated_default_is_a_warning(tmp_path):
    folder = tmp_path / "catalogue"
    folder.mkdir()
    text = (SHIPPED / "high_to_low.yaml").read_text().replace("default: identity\n", "")
    text = text.replace("  finish-pose:\n    parameters: [r, e, p]\n    commands:\n      - {command: say, args: [\"Well done!\"]}\n", "")
    (folder / "high_to_low.yaml").write_text(text)
    result = _pelea("check", "rehabilitation", "--catalogue", str(folder))
    assert result.returncode == 0
    assert result.stderr == (f"{folder}/high_to_low.yaml:5: warning: finish-pose not listed: sent as one command named "
                             "like the action; say 'default: identity' if that is meant\n")


def test_a_catalogue_folder_with_neither_file_is_an_error(tmp_path):
    result = _pelea("check", "rehabilitation", "--catalogue", str(tmp_path))
    assert result.returncode == 2
    assert result.stderr == f"--catalogue {tmp_path}: the folder has neither high_to_low.yaml nor low_to_high.yaml\n"


def test_the_classical_counter_parameters_never_reach_the_robot(compiled_dir):
    """One catalogue serves both targets: the counters the classical target adds are the compiler's."""
    info = UseCaseInfo.load(compiled_dir("rehabilitation", "classical") / "usecase.yaml")
    catalogue = HighToLow(SHIPPED / "high_to_low.yaml", info)
    step = Step("execute-pose", ["nao", "p1", "s1", "e1", "n0", "n3"])
    assert catalogue.translate(step) == [Command("perform-pose", ["e1"]), Command("say", ["Now you, p1."])]
    identity = HighToLow(None, info)
    assert identity.translate(Step("finish-pose", ["nao", "e1", "p1", "n0", "n1"])) == [
        Command("finish-pose", ["nao", "e1", "p1"])
    ]


def test_restorers_are_bookkeeping_whatever_the_default(compiled_dir, tmp_path):
    info = UseCaseInfo.load(compiled_dir("rehabilitation") / "usecase.yaml")
    strict = tmp_path / "strict.yaml"
    strict.write_text((SHIPPED / "high_to_low.yaml").read_text().replace("default: identity", "default: none"))
    catalogue = HighToLow(strict, info)
    assert catalogue.translate(Step("restore-island-2", [])) == []
    assert catalogue.translate(Step("resume-nominal-flow", [])) == []
