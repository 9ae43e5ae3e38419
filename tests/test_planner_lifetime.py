"""No planner outlives its session, and no temporary folder is left behind.

unified-planning starts a planner in a session of its own, out of reach of its node's process
group. Here decision support is made to plan with enhsp-opt (a JVM, started by unified-planning)
on a task it cannot finish soon; then the session ends by Ctrl-C, or by its own time-out, in the
middle of that call. Every process of the run carries TMPDIR=<run>/tmp: none may be left, and
neither may that folder.
"""

from __future__ import annotations

import signal
import time
from pathlib import Path

import pytest

from tests.conftest import IPC
from tests.system import Session


def _processes_of(run_dir: Path) -> list[int]:
    marker = f"TMPDIR={run_dir / 'tmp'}".encode()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if marker in (entry / "environ").read_bytes().split(b"\0") and \
                    (entry / "stat").read_text().rsplit(")", 1)[1].split()[0] != "Z":
                found.append(int(entry.name))
        except OSError:
            continue
    return found


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:  # it has ended meanwhile
        return b""


def _planner_running(session: Session) -> bool:
    trace = session.trace_path()
    return trace is not None and any(b"java" in _cmdline(pid) for pid in _processes_of(trace.parent))


@pytest.mark.parametrize("ending", ["ctrl-c", "time-out"])
def test_a_session_ended_during_a_long_planner_call_leaves_nothing(tmp_path, ending):
    args = ["--domain", str(IPC / "blocks" / "domain.pddl"), "--problem", str(IPC / "blocks" / "probBLOCKS-12-0.pddl"),
            "--set", "decision_support.planner=enhsp-opt"]
    session = Session(tmp_path, [*args, "--timeout", "15" if ending == "time-out" else "300"])
    try:
        session.wait_for(lambda: _planner_running(session), timeout=120, what="enhsp-opt planning")
        run_dir = session.trace_path().parent
        if ending == "ctrl-c":
            session.process.send_signal(signal.SIGINT)
            assert session.wait(timeout=60) == 130, session.output()
        else:
            assert session.wait(timeout=120) == 3, session.output()
        deadline = time.monotonic() + 10
        while _processes_of(run_dir) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _processes_of(run_dir) == []
        assert not (run_dir / "tmp").exists()
    finally:
        session.close()
