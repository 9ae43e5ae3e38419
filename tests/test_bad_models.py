"""A corpus of hand-written bad models, each pinned to its exact one-line message.

Every mistake an expert can make gets ``FILE:LINE: what is wrong, and how to fix it``,
exit code 2, no traceback, and no output folder; an existing folder is left untouched.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BAD = Path(__file__).resolve().parent / "bad_models"

EXPECTED = {
    "action-without-from": (20, "invalid model: Element 'action': The attribute 'from' is required but missing; see docs/model-format.md for the expected structure"),
    "bad-name": (20, "invalid model: Element 'action', attribute 'name': [facet 'pattern'] The value 'look around' is not accepted by the pattern '[A-Za-z][A-Za-z0-9_\\-]*'; see docs/model-format.md for the expected structure"),
    "counter-not-internal": (27, 'for-loop counter \'waves\' must be an internal function; declare it kind="internal"'),
    "duplicate-action": (24, "action 'wave' is defined twice (first at line 23); rename one"),
    "duplicate-predicate": (12, "'seen' is declared twice (first at line 9); keep one"),
    "duplicate-state": (25, "state 'idle' is defined twice (first at line 19); rename one"),
    "empty": (1, 'malformed XML: Document is empty; fix the markup (every element closed, attributes quoted)'),
    "event-fact-unbound": (32, "event 'person-left' adds a fact with ?q, which is not one of its <param>s; add <param name='q'>"),
    "event-without-island": (28, "event 'person-left' has no way back to an island: put the nominal flow in an <island> with a restoration point"),
    "goal-unproducible": (42, "no state can produce goal (gone ann): no action adds 'gone' and the initial state lacks it; add an action that adds it or put it in <init>"),
    "loop-exit-undefined": (27, "the loop at state 'seen-person' has no exit: exit='leave' must be an action leaving it"),
    "loop-without-exit": (27, "the loop at state 'seen-person' has no exit: exit='wave' must be an action leaving it"),
    "not-a-model": (2, '<project> is not a use-case model: the root element must be <use-case name=... format="1">'),
    "object-in-state": (22, "'ann' in (seen ...) must be a variable like ?ann"),
    "object-of-wrong-type": (42, "'robbie' is a robot, but 'done' expects a person there"),
    "reserved-name": (11, "'restore' is reserved by the compiler; rename it"),
    "restoration-point-outside-island": (21, "restoration point 'idle' of island 'meeting' must be a state inside that island"),
    "static-predicate-changed": (23, "'wave' changes static predicate 'greeted'; mark it sensed or internal"),
    "truncated": (30, "malformed XML: AttValue: ' expected; fix the markup (every element closed, attributes quoted)"),
    "unclosed-element": (28, 'malformed XML: Opening and ending tag mismatch: state line 19 and workflow; fix the markup (every element closed, attributes quoted)'),
    "undefined-function": (27, "undefined function 'pulses'; declare it in <functions>"),
    "undefined-object": (42, "'bob' is not an object of the problem; add <object name='bob'>"),
    "undefined-predicate": (22, "undefined predicate 'spotted'; declare it in <predicates>"),
    "undefined-state": (20, "action 'look' to='seen-persn' names no state; define <state id='seen-persn'>"),
    "undefined-type": (12, "'gone' uses undefined type 'human'; declare it in <types>"),
    "unknown-element": (20, "invalid model: Element 'transition': This element is not expected; see docs/model-format.md for the expected structure"),
    "unknown-fact-kind": (11, "invalid model: Element 'predicate', attribute 'kind': [facet 'enumeration'] The value 'remembered' is not an element of the set 'sensed', 'internal', 'static'; see docs/model-format.md for the expected structure"),
    "unreachable-state": (20, "no action reaches state 'forgotten' from start 'idle'; connect it or remove it"),
    "variable-type-conflict": (24, "in 'finish', ?r is a robot in (seen ...) but a person in (done ...); use two variables or fix the predicate types"),
    "wrong-arity": (24, "'done' takes 1 argument(s) (done ?p), got 2; fix the args"),
}



def _compile(model: Path, outdir: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pelea_py.cli", "compile", str(model), "-o", str(outdir)],
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_the_corpus_covers_every_bad_model_file():
    assert sorted(p.stem for p in BAD.glob("*.xml")) == sorted(EXPECTED)
    assert len(EXPECTED) >= 20


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_model_gives_one_line_and_writes_nothing(name, tmp_path):
    line, message = EXPECTED[name]
    outdir = tmp_path / "out"
    result = _compile(BAD / f"{name}.xml", outdir)
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr == f"{BAD / name}.xml:{line}: {message}\n"
    assert not outdir.exists()
    assert list(tmp_path.iterdir()) == []  # no staging folder left behind either


def test_a_bad_model_leaves_an_existing_output_folder_untouched(tmp_path):
    outdir = tmp_path / "out"
    outdir.mkdir()
    (outdir / "domain.pddl").write_text("previous domain")
    result = _compile(BAD / "wrong-arity.xml", outdir)
    assert result.returncode == 2
    assert [p.name for p in outdir.iterdir()] == ["domain.pddl"]
    assert (outdir / "domain.pddl").read_text() == "previous domain"


def test_a_missing_model_file_is_reported_not_raised(tmp_path):
    result = _compile(tmp_path / "nowhere.xml", tmp_path / "out")
    assert result.returncode == 2
    assert result.stderr == f"{tmp_path / 'nowhere.xml'}:1: cannot read the model: No such file or directory\n"
