"""The runs folder: the live run told from a stale or corrupt record, old runs pruned, ROS logs kept in the run."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from pelea_py.app.runs import current_run, prune_runs


def _run_folder(root, stamp: str):
    folder = root / f"20261213-{stamp}-rehabilitation-1"
    (folder / "logs").mkdir(parents=True)
    return folder


def test_a_stale_or_corrupt_current_run_is_no_run(tmp_path):
    record = tmp_path / "current-run.json"
    assert current_run(tmp_path) is None
    record.write_text("{not json")
    assert current_run(tmp_path) is None
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    live = {"domain_id": 7, "session": tmp_path.name, "run_dir": str(tmp_path)}  # as a launcher writes it
    record.write_text(json.dumps({**live, "pid": dead.pid}))
    assert current_run(tmp_path) is None
    record.write_text(json.dumps({**live, "pid": os.getpid()}))
    assert current_run(tmp_path)["pid"] == os.getpid()


def test_old_runs_are_pruned_but_never_the_live_one(tmp_path):
    folders = [_run_folder(tmp_path, f"0900{i:02d}") for i in range(6)]
    (tmp_path / "my-notes").mkdir()  # not a run folder: never touched
    (tmp_path / "current-run.json").write_text(json.dumps({"pid": os.getpid(), "run_dir": str(folders[0])}))
    removed = prune_runs(tmp_path, keep=3, spare=folders[-1])
    assert removed == [f.name for f in folders[1:3]]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [folders[0].name, *(f.name for f in folders[3:]), "my-notes", "current-run.json"])


def test_ros_logs_go_into_the_run_folder_not_home(tmp_path):
    home = tmp_path / "home"
    home.mkdir()
    env = {**os.environ, "HOME": str(home), "PELEA_KEEP_RUNS": "1"}
    for _ in range(2):
        done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set",
                               "sim_robot.command_duration=0.05", "--runs-dir", str(tmp_path / "runs")],
                              capture_output=True, text=True, timeout=300, env=env)
        assert done.returncode == 0, done.stdout[-1500:]
    assert list(home.iterdir()) == []  # no ~/.ros/log
    (run,) = [p for p in (tmp_path / "runs").iterdir() if p.is_dir()]  # the older run was pruned
    assert list((run / "ros-log").glob("*.log"))
