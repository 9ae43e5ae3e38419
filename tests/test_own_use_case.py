"""A domain expert's own use case, in their own folder, runs the first time.

The memory game of ``tests/own_use_case`` (model and catalogues side by side) is
copied to a folder outside the project and run through ``pelea run MODEL.xml``
and ``pelea inject``, as a care professional would: nothing is copied into the
project, the catalogues next to the model are the ones the robot is told with,
and an event given a wrong-typed object is refused before anything is published.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

OWN = Path(__file__).resolve().parent / "own_use_case"


@pytest.fixture()
def folder(tmp_path) -> Path:
    mine = tmp_path / "care-team" / "memory-game"
    shutil.copytree(OWN, mine)
    return mine


def _pelea(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True, timeout=120)


def test_own_model_with_own_catalogues_runs_and_recovers_from_an_injected_event(folder, run):
    before = sorted(p.relative_to(ROOT) for p in (ROOT / "catalogues").rglob("*"))
    session = run(str(folder / "model.xml"), "--problem", "morning", "--timeout", "120",
                  "--set", "sim_robot.delay_once=show-cards=8")
    session.wait_for_dispatch("show-cards")

    refused = session.cli("inject", "resident-tired", "pepper")
    assert refused.returncode == 2
    assert refused.stderr == ("pelea inject: 'pepper' is a robot, but event 'resident-tired' takes a resident as ?res "
                              "(a resident: maria); nothing published\n")
    injected = session.cli("inject", "resident-tired", "maria")
    assert injected.returncode == 0, injected.stderr
    assert session.wait() == 0, session.output()

    assert [e["args"] for e in session.bodies("/robot/events")] == [["maria"]]  # the refused one never went out
    recovery = [s["name"] for s in session.plans()[-1]["steps"]]
    assert recovery[:3] == ["offer-break", "restore-island-2", "show-cards"]
    said = [c for command in session.bodies("/robot/command") for c in command["commands"]]
    assert {"command": "say", "args": ["Good morning, maria! I am pepper."]} in said
    assert {"command": "say", "args": ["Let's rest a moment, maria."]} in said
    restorer = [c for c in session.bodies("/robot/command") if c["step"]["name"] == "restore-island-2"]
    assert restorer and all(c["commands"] == [] for c in restorer)  # bookkeeping: nothing for the robot to do
    assert "catalogues (from the model's folder)" in session.output()
    assert sorted(p.relative_to(ROOT) for p in (ROOT / "catalogues").rglob("*")) == before


def test_a_model_with_several_problems_needs_one_chosen(folder, tmp_path):
    result = _pelea("run", str(folder / "model.xml"), "--runs-dir", str(tmp_path / "runs"))
    assert result.returncode == 2
    assert result.stderr == (f"{folder / 'model.xml'}:6: the model has 2 problems (morning, afternoon); "
                             "choose one with --problem NAME\n")
    unknown = _pelea("run", str(folder / "model.xml"), "--problem", "evening", "--runs-dir", str(tmp_path / "runs"))
    assert unknown.returncode == 2
    assert unknown.stderr == (f"{folder / 'model.xml'}:6: no problem named 'evening' in the model "
                              "(problems: morning, afternoon)\n")
    assert list((tmp_path / "runs").iterdir()) == []


@pytest.mark.parametrize(("setting", "message"), [
    ("high_to_low.catalog=x.yaml", "--set high_to_low.catalog: high_to_low has no parameter 'catalog' (parameters: "
                                   "catalogue; see docs/catalogues.md#node-parameters)"),
    ("execution.action_timeout=soon", "--set execution.action_timeout=soon: action_timeout takes a number"),
    ("robot.seed=1", "--set names unknown node 'robot' (nodes: sim_robot, low_to_high, high_to_low, execution, "
                     "decision_support, monitoring)"),
])
def test_a_setting_no_node_knows_is_an_error(folder, tmp_path, setting, message):
    result = _pelea("run", str(folder / "model.xml"), "--problem", "morning", "--set", setting,
                    "--runs-dir", str(tmp_path / "runs"))
    assert (result.returncode, result.stderr) == (2, message + "\n")


@pytest.mark.parametrize(("event", "message"), [
    ("resident-tired pepper", "pelea run: --inject-after show-cards: 'pepper' is a robot, but event 'resident-tired' "
                              "takes a resident as ?res (a resident: maria)"),
    ("resident-left maria", "pelea run: --inject-after show-cards: unknown event 'resident-left' for use case "
                            "'memory-game' (events: resident-tired)"),
    ("", "--inject-after takes ACTION \"EVENT ARGS...\", got 'show-cards' ''"),
])
def test_a_wrong_injection_is_refused_before_the_run(folder, tmp_path, event, message):
    result = _pelea("run", str(folder / "model.xml"), "--problem", "morning", "--inject-after", "show-cards", event,
                    "--runs-dir", str(tmp_path / "runs"))
    assert (result.returncode, result.stderr) == (2, message + "\n")
    assert not any((tmp_path / "runs").glob("*"))  # no run folder
