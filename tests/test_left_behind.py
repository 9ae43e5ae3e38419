"""Nothing is left outside the run folder: after a normal run, a time-out, Ctrl-C and a SIGKILL of the launcher.

Outside the run folder means the user's home (``~/.ros/log``), the temp folder
(planners' and unified-planning's files), Fast DDS's shared memory in
``/dev/shm``, and processes. A SIGKILL leaves the killed launcher's own
shared-memory files (nobody can remove them at that moment): the next
``pelea run`` removes them before it starts.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from pelea_py.ros.shared_memory import MIN_AGE, SHM, clean_stale, stale_files
from tests.system import Session, alive


@pytest.fixture()
def outside(tmp_path, monkeypatch):
    """A fresh home and temp folder for the runs, and the shared-memory files present before."""
    home, tmp = tmp_path / "home", tmp_path / "tmp"
    home.mkdir()
    tmp.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.setenv("TMPDIR", str(tmp))
    return home, tmp, set(os.listdir(SHM))


def _until(predicate, what, timeout: float = 60.0) -> None:
    """Wait for a condition (generous limit: a busy machine is slow, never wrong); ``what`` may be
    a function, to say at the time of failure what was seen."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f"timed out waiting for {what() if callable(what) else what}"
        time.sleep(0.1)


def _stale_since(before: set[str]) -> list[str]:
    return sorted(p.name for p in stale_files(min_age=0.0) if p.name not in before and p.exists())


def _assert_nothing_left(session: Session, outside) -> None:
    home, tmp, before = outside
    for pid in session.node_pids().values():
        _until(lambda pid=pid: not alive(pid), f"node {pid} to end")
    assert list(home.iterdir()) == [] and list(tmp.iterdir()) == []
    assert _stale_since(before) == []


@pytest.mark.parametrize(("how", "args", "code"), [
    ("normal", [], 0),
    ("time-out", ["--timeout", "6", "--set", "sim_robot.delay_once=greet-patient=60"], 3),
    ("ctrl-c", ["--set", "sim_robot.delay_once=greet-patient=60"], 130),
])
def test_a_run_leaves_nothing_outside_its_folder(tmp_path, outside, how, args, code):
    session = Session(tmp_path, ["rehabilitation", "--set", "sim_robot.command_duration=0.05", *args])
    try:
        if how == "ctrl-c":
            session.wait_for_dispatch("greet-patient")
            os.kill(session.process.pid, signal.SIGINT)
        assert session.wait(120) == code, session.output()
        _assert_nothing_left(session, outside)
    finally:
        session.close()


def _reaper_of(launcher: int) -> int:
    """The run's reaper (a child of its launcher), which tidies after a killed launcher."""
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and b"pelea_py.app.reaper" in (entry / "cmdline").read_bytes() \
                    and int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1]) == launcher:
                return int(entry.name)
        except (OSError, ValueError, IndexError):
            continue
    raise AssertionError(f"launcher {launcher} has no reaper")


def test_after_a_sigkill_of_the_launcher_the_next_run_removes_what_it_left(tmp_path, outside):
    """Even when nothing of a run survived to tidy after it (its reaper killed with its launcher)."""
    home, tmp, before = outside
    killed = Session(tmp_path / "killed", ["rehabilitation", "--set", "sim_robot.delay_once=greet-patient=60"])
    try:
        killed.wait_for_dispatch("greet-patient")
        nodes = killed.node_pids()
        os.kill(_reaper_of(killed.process.pid), signal.SIGKILL)
        os.kill(killed.process.pid, signal.SIGKILL)
        killed.process.wait(30)
        for name, pid in nodes.items():  # they get SIGTERM when their launcher dies (and their guard sees it)
            _until(lambda pid=pid: not alive(pid),
                   lambda name=name, pid=pid: f"{name} (pid {pid}) to end; its log:\n{killed.node_log(name)}")
    finally:
        killed.close()
    left = _stale_since(before)
    assert left, "a killed launcher leaves its shared-memory files (else this test tests nothing)"
    _until(lambda: all(time.time() - (SHM / n).stat().st_mtime >= MIN_AGE for n in left if (SHM / n).exists()),
           "the killed run's files to be older than what the next run leaves alone")
    following = Session(tmp_path / "next", ["rehabilitation", "--set", "sim_robot.command_duration=0.05"])
    try:
        assert following.wait(120) == 0, following.output()
        assert [n for n in left if (SHM / n).exists()] == []
        _assert_nothing_left(following, outside)
    finally:
        following.close()


def test_only_dead_segments_are_removed(tmp_path):
    import fcntl

    def segment(name: str, age: float) -> None:
        for file in (name, f"{name}_el"):
            (tmp_path / file).write_bytes(b"")
            os.utime(tmp_path / file, (time.time() - age, time.time() - age))

    segment("fastrtps_0123456789abcdef", 60)  # dead
    segment("fastrtps_port7411", 60)  # dead port, with its semaphore
    (tmp_path / "sem.fastrtps_port7411_mutex").write_bytes(b"")
    segment("fastrtps_fedcba9876543210", 60)  # alive: its lock is held
    segment("fastrtps_aaaaaaaaaaaaaaaa", 0)  # just created: left alone
    (tmp_path / "someone-elses-file").write_bytes(b"")
    with open(tmp_path / "fastrtps_fedcba9876543210_el", "ab") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        assert clean_stale(tmp_path) == 2
    assert sorted(os.listdir(tmp_path)) == ["fastrtps_aaaaaaaaaaaaaaaa", "fastrtps_aaaaaaaaaaaaaaaa_el",
                                            "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",
                                            "someone-elses-file"]
