"""Nothing a stranger publishes stops a session: garbage on every topic is logged, dropped, survived."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.system import Session


@pytest.fixture()
def session(tmp_path):
    started = Session(tmp_path, ["rehabilitation", "--timeout", "180", "--set", "sim_robot.command_duration=0.4"])
    yield started
    started.close()


def test_garbage_on_every_topic_is_dropped_and_the_session_reaches_its_goal(session):
    session.wait_for_dispatch("detect-patient")
    flood = subprocess.run([sys.executable, "-m", "tests.garbage_publisher", str(session.runs), "6"],
                           env=session.env, capture_output=True, text=True, timeout=120)
    assert flood.returncode == 0, flood.stderr
    assert session.wait() == 0, session.output()
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"
    logs = {p.stem: p.read_text(errors="replace") for p in session.trace_path().parent.glob("logs/*.log")}
    for node in ("monitoring", "execution", "decision_support", "high_to_low", "low_to_high", "sim_robot"):
        assert "dropped a message" in logs[node], node
        assert "Traceback" not in logs[node] or "rejected a message" in logs[node], node
    # a well-formed dispatch of an action the domain does not have reaches the robot, which refuses it
    refused = [f for f in session.bodies("/robot/feedback") if f["step"]["name"] == "fly-to-the-moon"]
    assert refused and {f["status"] for f in refused} == {"failed"}
    assert any(r.get("malformed") for r in session.records())  # and the trace kept what it saw
    # a message over the size limit is one short line in a log and its size in the trace, never its payload
    assert any(r.get("oversized", 0) > 1024 * 1024 for r in session.records())
    for node, text in logs.items():
        assert max(map(len, text.splitlines())) < 4000, node
    assert max(map(len, session.trace_path().read_text().splitlines())) < 600 * 1024
