"""The two-child free-play scenario end to end: an upset anywhere is recovered.

One session per moment — during each child's activity, in the closing phase, before the
play island — each with the real nodes over DDS, the event aimed with ``--inject-after``
(by arguments and occurrence). Each reaches the goal, and after every restore no activity
is led without its own invitation. Then ``--inject-after`` targets that cannot fire.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.system import Session


def _steps(session: Session) -> list[tuple[str, tuple[str, ...]]]:
    return [(d["step"]["name"], tuple(d["step"]["args"])) for d in session.bodies("/pelea/action_dispatch")]


def _every_activity_invited_after_each_restore(steps) -> None:
    invited: set[tuple[str, ...]] = set()
    for name, args in steps:
        if name == "restore-island-1":
            invited = set()
        elif name == "invite-child":
            invited.add(args)
        elif name == "lead-activity":
            assert args in invited, f"{args} led without an invitation after the restore: {steps}"
            invited.discard(args)


@pytest.mark.parametrize(("target", "child", "recovery_starts"), [
    ("lead-activity ana nao dance", "ana", ["comfort-child", "restore-island-1", "invite-child"]),
    ("lead-activity ben nao drums", "ben", ["comfort-child", "restore-island-1", "invite-child"]),
    ("say-goodbye#1", "ana", ["comfort-child", "resume-nominal-flow", "say-goodbye"]),
    ("open-play", "ben", ["comfort-child", "resume-nominal-flow", "invite-child"]),
], ids=["ana-playing", "ben-playing", "closing-phase", "before-the-island"])
def test_an_upset_child_is_recovered_wherever_it_happens(run, target, child, recovery_starts):
    session = run("free-play", "--timeout", "120", "--set", "sim_robot.command_duration=0.3",
                  "--inject-after", target, f"child-upset {child}")
    assert session.wait() == 0, session.output()
    assert [e["args"] for e in session.bodies("/robot/events")] == [[child]]
    recovery = [s["name"] for s in session.plans()[-1]["steps"]]
    assert recovery[:3] == recovery_starts
    steps = _steps(session)
    _every_activity_invited_after_each_restore(steps)
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"


def test_inject_after_aims_at_the_nth_occurrence(run):
    session = run("free-play", "--timeout", "120", "--set", "sim_robot.command_duration=0.2",
                  "--inject-after", "say-goodbye#2", "child-upset ben")
    assert session.wait() == 0, session.output()
    order = [("event" if r["topic"] == "/robot/events" else r["message"]["body"]["step"]["name"])
             for r in session.records() if r["topic"] in ("/robot/events", "/pelea/action_dispatch")]
    goodbyes = [i for i, what in enumerate(order) if what == "say-goodbye"]
    assert order.count("event") == 1 and goodbyes[1] < order.index("event")  # after the second goodbye only


def _pelea(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(("target", "message"), [
    ("lead-activty", "pelea run: --inject-after lead-activty: 'lead-activty' is not an action of the domain (did you "
                     "mean 'lead-activity'?) (actions: "
                     "comfort-child, end-play, invite-child, lead-activity, open-play, restore-island-1, "
                     "resume-nominal-flow, say-goodbye)"),
    ("lead-activity ana dance", "pelea run: --inject-after lead-activity ana dance: 'lead-activity' takes 3 "
                                "argument(s), got 2"),
    ("lead-activity ana nao dance#0", "--inject-after 'lead-activity ana nao dance#0': after '#' comes the "
                                      "occurrence, a whole number from 1"),
])
def test_an_inject_after_target_that_cannot_be_is_refused_before_the_run(tmp_path, target, message):
    result = _pelea("run", "free-play", "--inject-after", target, "child-upset ana", "--runs-dir", str(tmp_path / "r"))
    assert (result.returncode, result.stderr) == (2, message + "\n")
    assert not any((tmp_path / "r").glob("*"))


def test_an_inject_after_target_the_first_plan_lacks_stops_the_session(run):
    session = run("free-play", "--timeout", "120", "--inject-after", "lead-activity ana nao drums", "child-upset ana")
    assert session.wait() == 2, session.output()
    assert "FAILED: --inject-after lead-activity ana nao drums: no step of the first plan matches it" in session.output()


def test_a_time_budget_keeps_the_play_going_until_the_robot_clock_says_so(run):
    """The budget of tests/models/timed-play.xml: a while-loop on the sensed (time-over) of the robot's clock."""
    from tests.conftest import ROOT

    budget = 6.0
    session = run(str(ROOT / "tests" / "models" / "timed-play.xml"), "--timeout", "120",
                  "--set", "sim_robot.command_duration=0.3", "--set", f"sim_robot.clock=time-over={budget:g}")
    assert session.wait() == 0, session.output()
    commands = [r["t"] for r in session.records() if r["topic"] == "/robot/command"]
    end_play = [r["t"] for r in session.records() if r["topic"] == "/robot/command"
                and r["message"]["body"]["step"]["name"] == "end-play"]
    assert end_play and end_play[0] - commands[0] >= budget  # the play closed only once time was over
    replans = [s["message"] for s in session.bodies("/pelea/status") if s["replans"]]
    assert any("sensed -(time-over)" in m for m in replans)  # a round the plan thought last was not
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"
