"""A day of sessions on one server (``pelea serve``): each in its namespace and domain, none disturbing another."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.system import private_domain_id

ROOT = Path(__file__).resolve().parent.parent


def _serve(folder: Path, day: str, timeout: float = 400) -> subprocess.CompletedProcess:
    (folder / "day.yaml").write_text(day)
    env = dict(os.environ, PYTHONPATH=str(ROOT), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_DOMAIN_ID=str(private_domain_id()))
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", "serve", "day.yaml", "--runs-dir", "runs",
                           "--timeout", "240"], cwd=folder, env=env, capture_output=True, text=True, timeout=timeout)


def _traces(folder: Path) -> dict[str, list[dict]]:
    """Each session's trace, by the namespace it ran in."""
    found = {}
    for path in (folder / "runs").glob("*/trace.jsonl"):
        records = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
        found[records[0]["namespace"].strip("/")] = records
    return found


def _rooms(count: int, steps: list[str]) -> str:
    lines = ["sessions:"]
    for number in range(count):
        lines += [f"  - name: room{number + 1}", "    model: rehabilitation",
                  f"    inject_after: [[{steps[number % len(steps)]}, patient-left p1]]",
                  "    set: [sim_robot.command_duration=0.05]"]
    return "\n".join(lines) + "\n"


def _check_day(folder: Path, done: subprocess.CompletedProcess, rooms: int, steps: list[str]) -> None:
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"day: {rooms} of {rooms} session(s) reached their goal" in done.stdout, done.stdout
    traces = _traces(folder)
    assert sorted(traces) == sorted(f"room{n + 1}" for n in range(rooms))
    for number in range(rooms):
        records = traces[f"room{number + 1}"]
        session = records[0]["session"]
        messages = [r for r in records if "message" in r]
        assert messages and all(r["message"]["session"] == session for r in messages), "another session was heard"
        assert not [r for r in records if "other_run" in r or "rejected" in r]
        dispatched = [r["message"]["body"]["step"]["name"] for r in messages if r["topic"] == "/pelea/action_dispatch"]
        event_at = steps[number % len(steps)]
        reasons = [r["message"]["body"]["reason"] for r in messages if r["topic"] == "/pelea/replan_request"]
        assert any("patient-left p1" in reason for reason in reasons), reasons  # its own event, at its own step
        assert "search-patient" in dispatched[dispatched.index(event_at):], dispatched  # recovered after it


def test_two_sessions_of_a_day_each_recover_from_their_own_event_and_hear_only_themselves(tmp_path):
    steps = ["greet-patient", "correct-pose"]
    _check_day(tmp_path, _serve(tmp_path, _rooms(2, steps)), 2, steps)


@pytest.mark.soak
def test_ten_sessions_of_a_day_at_once(tmp_path):
    steps = ["identify-patient", "greet-patient", "go-to-training-area", "start-training", "execute-pose",
             "correct-pose", "finish-pose"]
    _check_day(tmp_path, _serve(tmp_path, _rooms(10, steps), timeout=900), 10, steps)


def test_a_session_that_cannot_start_leaves_the_others_running(tmp_path):
    day = _rooms(1, ["correct-pose"]) + "  - name: broken\n    model: no-such-scenario\n"
    done = _serve(tmp_path, day)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "day: 1 of 2 session(s) reached their goal" in done.stdout, done.stdout
    table = done.stdout.split("day: ", 1)[1]
    assert re.search(r"room1 +exit 0 .*GOAL REACHED", table) and re.search(r"broken +exit 2 .*unknown scenario", table), table


@pytest.mark.parametrize(("day", "says"), [
    ("sessions:\n  - name: room1\n    modle: rehabilitation\n", "day.yaml:3: unknown key 'modle'"),
    ("sessions:\n  - name: room1\n    model: rehabilitation\n  - name: room1\n    model: blocks-game\n",
     "day.yaml:4: name 'room1' is given to two sessions"),
    ("sessions:\n  - name: 1st\n    model: rehabilitation\n", "day.yaml:2: name '1st' is not a namespace"),
    ("sessions:\n  - model: rehabilitation\n", "day.yaml:2: a session needs a name"),
    ("sessions: [\n", "day.yaml:2: malformed YAML"),  # the end of the file, where the [ is still open
    ("rooms: []\n", "day.yaml:1: a day file is a mapping with one key, sessions"),
])
def test_a_day_file_that_cannot_run_is_refused_in_one_line_before_anything_starts(tmp_path, day, says):
    done = _serve(tmp_path, day, timeout=60)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and done.stderr.startswith(says), done.stderr
    assert not list(tmp_path.glob("runs/day-*"))
