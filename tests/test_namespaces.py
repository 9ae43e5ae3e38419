"""Sessions in namespaces: several on one ROS domain, from one runs folder, never hearing each other."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

from tests.system import private_domain_id, session_env


def test_two_namespaced_sessions_on_one_domain_each_recover_and_hear_only_themselves(tmp_path):
    runs = tmp_path / "runs"
    env = session_env(runs, private_domain_id())
    events = {"room1": "correct-pose", "room2": "finish-pose nao e1 p1#2"}
    processes = {}
    try:
        for room, step in events.items():
            out = open(tmp_path / f"{room}.out", "wb")
            processes[room] = (subprocess.Popen(
                [sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--namespace", room,
                 "--set", "sim_robot.command_duration=0.2", "--inject-after", step, "patient-left p1"],
                env=env, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True), out)
        for room, (process, _) in processes.items():
            assert process.wait(timeout=180) == 0, (tmp_path / f"{room}.out").read_text()
    finally:
        for process, out in processes.values():
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait(timeout=10)
            out.close()
    for room in events:
        output = (tmp_path / f"{room}.out").read_text()
        assert f"namespace /{room}" in output and "GOAL REACHED" in output and "EVENT patient-left p1" in output
        assert "another run" not in output and "rejected" not in output  # the other session is never heard
    traces = {}
    for trace in runs.glob("*/trace.jsonl"):
        records = [json.loads(line) for line in trace.read_text().splitlines()]
        traces[records[0]["namespace"]] = records
    assert sorted(traces) == ["/room1", "/room2"]
    for records in traces.values():
        session = records[0]["session"]
        heard = [r for r in records if r["topic"] not in ("launcher", "observer")]
        assert heard and all(r.get("message", {}).get("session") == session for r in heard)  # only its own
        feedback = [r["message"]["body"]["message"] for r in heard if r["topic"] == "/robot/feedback"]
        assert any("say(Hello, p1!)" in text for text in feedback)  # the node's own settings: its catalogue
