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

#: A launcher that starts the node (without the parent-death signal) and then waits to be killed.
LAUNCHER = """
import os, subprocess, sys, time
env = dict(os.environ, {variable}=str(os.getpid()))
log = open(sys.argv[1], "wb")
node = subprocess.Popen([sys.executable, "-c", sys.argv[2]], env=env, stdout=subprocess.PIPE, stderr=log)
print(node.stdout.readline().decode().strip(), flush=True)
time.sleep(3600)
"""


def test_a_node_whose_stop_hangs_ends_after_its_launcher_is_killed(tmp_path):
    log = tmp_path / "node.log"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    launcher = subprocess.Popen(
        [sys.executable, "-c", LAUNCHER.format(variable=LAUNCHER_PID_VARIABLE), str(log), HUNG_NODE],
        stdout=subprocess.PIPE, env=env, cwd=ROOT,
    )
    try:
        node = int(launcher.stdout.readline())
        assert alive(node)
        launcher.kill()
        launcher.wait(30)
        deadline = time.monotonic() + 60  # generous: only "it ends" is asserted, not how fast
        while alive(node) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(node), f"node {node} outlived its killed launcher:\n{log.read_text()}"
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait(30)
    said = log.read_text()
    assert f"the launcher (pid {launcher.pid}) is gone: stopping" in said
    stuck_line = HUNG_NODE.splitlines().index("    time.sleep(3600)  # stuck here") + 1
    assert "ending now; where each thread was" in said, said
    assert f'File "<string>", line {stuck_line} in <module>' in said, said  # where the main thread hung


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
