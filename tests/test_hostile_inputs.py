"""Nonsense on the command line or at the editor's door: one line, exit 2, nothing started, no traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from pelea_py.editor.server import EditorState, create_app

ROOT = Path(__file__).resolve().parent.parent


def _pelea(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True, timeout=120,
                          cwd=cwd)


def _one_line_refusal(done: subprocess.CompletedProcess) -> str:
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""
    (line,) = done.stderr.splitlines()
    return line


@pytest.mark.parametrize("runs_dir, said", [("/proc/1", "--runs-dir /proc/1: cannot"),
                                             ("/dev/null", "--runs-dir /dev/null: cannot be a runs folder")])
def test_a_runs_folder_that_cannot_be_one_is_refused(tmp_path, runs_dir, said):
    line = _one_line_refusal(_pelea("run", "rehabilitation", "--runs-dir", runs_dir, cwd=tmp_path))
    assert line.startswith(f"pelea run: {said}")
    assert list(tmp_path.iterdir()) == []  # nothing made, nothing started


@pytest.mark.parametrize("value", ["-5", "0", "nan", "1e309", "ten"])
def test_a_time_out_that_is_no_time_is_refused(tmp_path, value):
    line = _one_line_refusal(_pelea("run", "rehabilitation", "--timeout", value, cwd=tmp_path))
    assert line == f"pelea run: argument --timeout: '{value}' is not a number of seconds above 0 (see pelea run --help)"
    assert list(tmp_path.iterdir()) == []


def test_negative_restarts_and_counts_are_refused(tmp_path):
    line = _one_line_refusal(_pelea("run", "rehabilitation", "--max-restarts", "-1", cwd=tmp_path))
    assert "--max-restarts: '-1' is not a whole number from 0" in line
    assert "'-2' is not a whole number from 0" in _one_line_refusal(_pelea("echo", "/pelea/plan", "--count", "-2",
                                                                          cwd=tmp_path))


@pytest.mark.parametrize("setting, said", [
    ("sim_robot.command_duration=-1", "command_duration takes a number from 0"),
    ("sim_robot.failure_probability=2", "failure_probability takes a number from 0 to 1"),
    ("execution.action_timeout=0", "action_timeout takes a number above 0"),
    ("sim_robot.sensor_period=-0.5", "sensor_period takes a number above 0"),
])
def test_a_parameter_out_of_its_range_is_refused_before_anything_starts(tmp_path, setting, said):
    line = _one_line_refusal(_pelea("run", "rehabilitation", "--set", setting, cwd=tmp_path))
    assert line == f"--set {setting}: {said}"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("content", ['{"pid": 1, "run_dir": 5}', '{"pid": "1", "domain_id": 3}', "[1, 2]",
                                     '{"pid": 999999999, "domain_id": 3, "session": "s", "run_dir": "/tmp"}'])
def test_a_current_run_file_of_nonsense_is_no_session(tmp_path, content):
    (tmp_path / "current-run.json").write_text(content)
    line = _one_line_refusal(_pelea("status", "--runs-dir", str(tmp_path), cwd=tmp_path))
    assert line.startswith("pelea status: no running session found")


def test_a_port_that_is_none_is_refused(tmp_path):
    line = _one_line_refusal(_pelea("edit", "--port", "99999", "--no-browser", cwd=tmp_path))
    assert line == "pelea edit: argument --port: '99999' is not a port (1 to 65535, or 0 for a free one) (see pelea edit --help)"


def _editor(tmp_path: Path, host: str = "127.0.0.1") -> TestClient:
    model = tmp_path / "model.xml"
    model.write_text((ROOT / "scenarios" / "rehabilitation" / "model.xml").read_text())
    state = EditorState.open(model)
    state.runs_root = tmp_path / "runs"
    client = TestClient(create_app(state), base_url=f"http://{host}")
    client.get(f"/?token={state.token}")
    return client


def _a_run_folder(tmp_path: Path) -> str:
    run = tmp_path / "runs" / "20261218-000000-rehabilitation-1"
    run.mkdir(parents=True)
    (run / "trace.jsonl").write_text(json.dumps({"t": 1.0, "topic": "launcher", "started": True, "session": run.name})
                                     + "\n")
    return run.name


@pytest.mark.parametrize("query", ["width=" + "9" * 5000, "upto=" + "1" * 5000, "width=-3", "upto=1e3", "width=１２"])
def test_a_malformed_query_parameter_is_a_400_not_a_traceback(tmp_path, query):
    client = _editor(tmp_path)
    run = _a_run_folder(tmp_path)
    answer = client.get(f"/api/timeline?run={run}&{query}")
    assert answer.status_code == 400
    assert "whole number" in answer.text
    assert client.get(f"/api/timeline?run={run}&width=800").status_code == 200


@pytest.mark.parametrize("host", ["evil.example", "127.0.0.1:8080", "localhost.evil.example", "10.0.0.1"])
def test_a_request_naming_another_host_is_refused(tmp_path, host):
    client = _editor(tmp_path)
    assert client.get("/api/model").status_code == 200  # the editor's own host: served
    answer = client.get("/api/model", headers={"host": host})
    assert answer.status_code == 403 and "127.0.0.1" in answer.text
