"""A node ends once its launcher is gone, even when its own stop hangs (the exit guard).

``PR_SET_PDEATHSIG`` and rclpy's SIGTERM handler are the first line; these tests take
both away — a "node" whose stop never completes and a launcher killed by SIGKILL —
and check that the guard alone ends the node and says where it was stuck.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from pelea_py.ros.processes import GUARD_EXIT, LAUNCHER_PID_VARIABLE, ExitGuard, launcher_pid
from tests.system import alive

ROOT = Path(__file__).resolve().parent.parent

#: A node whose stop hangs: asked to stop, it never does (it sleeps in its main thread forever).
HUNG_NODE = """
import os, sys, time
from pelea_py.ros.processes import ExitGuard, launcher_pid
ExitGuard(launcher_pid(), stopping=lambda: False, request_stop=lambda: None, grace=0.5, period=0.05).start()
print(os.getpid(), flush=True)
while True:
    time.sleep(3600)  # stuck here
"""

#: A node that, once its launcher is gone, is stuck in a call into C that keeps the interpreter lock:
#: the guard's thread cannot run at all (as when rclpy's shutdown deadlocks holding it).
LOCKED_NODE = """
import ctypes, os, sys, time
from pelea_py.ros.processes import ExitGuard, launcher_pid
ExitGuard(launcher_pid(), stopping=lambda: False, request_stop=lambda: None, grace=0.5, period=0.05,
          stall_limit=3.0).start()
print(os.getpid(), flush=True)
while os.getppid() == launcher_pid():
    time.sleep(0.01)
ctypes.PyDLL("libc.so.6").sleep(3600)  # stuck here
"""

#: A launcher that starts the node (without the parent-death signal) and then waits to be killed.
LAUNCHER = """
import os, subprocess, sys, time
env = dict(os.environ, {variable}=str(os.getpid()))
log = open(sys.argv[1], "wb")
node = subprocess.Popen([sys.executable, "-c", sys.argv[2]], env=env, stdout=subprocess.PIPE, stderr=log)
print(node.stdout.readline().decode().strip(), flush=True)
time.sleep(3600)
"""


def _kill_launcher_and_wait_for(node_source: str, tmp_path: Path) -> tuple[int, str]:
    """Start ``node_source`` under a launcher, SIGKILL the launcher; the launcher's pid and the node's log
    once the node has ended (asserted, with a generous limit: only "it ends" is asserted, not how fast)."""
    log = tmp_path / "node.log"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    launcher = subprocess.Popen(
        [sys.executable, "-c", LAUNCHER.format(variable=LAUNCHER_PID_VARIABLE), str(log), node_source],
        stdout=subprocess.PIPE, env=env, cwd=ROOT,
    )
    try:
        node = int(launcher.stdout.readline())
        assert alive(node)
        launcher.kill()
        launcher.wait(30)
        deadline = time.monotonic() + 60
        while alive(node) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(node), f"node {node} outlived its killed launcher:\n{log.read_text()}"
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait(30)
    return launcher.pid, log.read_text()


def _stuck_line(source: str) -> int:
    return next(n for n, line in enumerate(source.splitlines(), 1) if line.endswith("# stuck here"))


def test_a_node_whose_stop_hangs_ends_after_its_launcher_is_killed(tmp_path):
    launcher, said = _kill_launcher_and_wait_for(HUNG_NODE, tmp_path)
    assert f"the launcher (pid {launcher}) is gone: stopping" in said
    assert "ending now; where each thread was" in said, said
    assert f'File "<string>", line {_stuck_line(HUNG_NODE)} in <module>' in said, said  # where it hung


def test_a_node_stuck_holding_the_interpreter_lock_ends_too(tmp_path):
    _, said = _kill_launcher_and_wait_for(LOCKED_NODE, tmp_path)
    assert f'File "<string>", line {_stuck_line(LOCKED_NODE)} in <module>' in said, said


def test_the_guard_asks_for_the_normal_stop_first_and_waits_its_grace():
    asked: list[str] = []
    guard = ExitGuard(parent=-1, stopping=lambda: False, request_stop=lambda: asked.append("stop"), grace=5.0)
    guard.check(now=100.0)  # the parent is not ours any more: the launcher is gone
    guard.check(now=104.9)  # within the grace: the node is left to stop normally
    assert asked == ["stop"]


def test_a_stop_begun_by_a_signal_starts_the_grace_too():
    stopping = False
    guard = ExitGuard(parent=os.getppid(), stopping=lambda: stopping, request_stop=lambda: None, grace=5.0)
    guard.check(now=10.0)
    assert guard.stop_seen is None  # launcher alive, no stop: nothing to do
    stopping = True
    guard.check(now=11.0)
    assert guard.stop_seen == 11.0


def test_the_launcher_pid_comes_from_the_environment_only():
    assert launcher_pid({LAUNCHER_PID_VARIABLE: "4242"}) == 4242
    assert launcher_pid({}) is None  # a node run by hand has no launcher to watch
    assert launcher_pid({LAUNCHER_PID_VARIABLE: "x"}) is None


def test_the_guard_exit_code_reads_as_ended_by_sigterm():
    assert GUARD_EXIT == 128 + signal.SIGTERM
