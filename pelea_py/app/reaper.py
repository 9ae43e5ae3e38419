"""The run's reaper: a process of its own that ends the run if its launcher dies without doing so.

A launcher killed by SIGKILL can stop nothing. Its nodes get SIGTERM from the kernel
(``PR_SET_PDEATHSIG``) and stop by themselves — but a node stopped with SIGSTOP
takes no signal but SIGKILL until it is continued, and outlived its launcher; and
what the launcher tidies on its way out (the run's ``current-run.json``, its
``tmp/`` folder, the Fast DDS shared memory of its participants) was left behind.

The launcher starts this reaper in a session of its own (a signal to the launcher's
process group does not reach it) and tells it the nodes' process ids on its standard
input whenever they change. The launcher's normal end says ``done``; an end of input
without it means the launcher is gone. The reaper then does, from outside, what the
launcher would have done: SIGTERM and SIGCONT to each node's process group (a stopped
node takes its SIGTERM once continued), SIGKILL to what is left after a grace, and the
run's files and shared memory removed.

Run as ``python -m pelea_py.app.reaper RUN_DIR CURRENT_RUN DOMAIN_ID``.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import sys
import time
from collections.abc import Iterable
from pathlib import Path

from pelea_py.ros.shared_memory import clean_domain, clean_stale

#: Seconds the nodes have to stop on SIGTERM before SIGKILL.
GRACE = 2.0
DONE = "done"


def end_run(pids: Iterable[int], run_dir: Path, current_run: Path, launcher: int, domain_id: int,
            grace: float = GRACE) -> None:
    """What the launcher does on its way out, done for a launcher that could not."""
    groups = [pid for pid in pids if _alive(pid)]
    for pid in groups:
        _signal(pid, signal.SIGTERM)
        _signal(pid, signal.SIGCONT)  # a stopped node takes its SIGTERM only once it runs again
    deadline = time.monotonic() + grace
    while time.monotonic() < deadline and any(_alive(pid) for pid in groups):
        time.sleep(0.05)
    for pid in groups:
        if _alive(pid):
            _signal(pid, signal.SIGKILL)
    shutil.rmtree(run_dir / "tmp", ignore_errors=True)
    with contextlib.suppress(OSError, ValueError):
        if json.loads(current_run.read_text()).get("pid") == launcher:
            current_run.unlink()
    clean_stale(min_age=0.0)
    clean_domain(domain_id, min_age=0.0)


def _signal(group: int, sig: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(group, sig)


def _alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def main(argv: list[str]) -> int:
    run_dir, current_run, domain_id = Path(argv[1]), Path(argv[2]), int(argv[3])
    launcher = os.getppid()
    pids: list[int] = []
    for line in sys.stdin:
        words = line.split()
        if words == [DONE]:
            return 0
        pids = [int(word) for word in words if word.isdigit()]
    end_run(pids, run_dir, current_run, launcher, domain_id)
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C in the terminal is the launcher's to handle
    sys.exit(main(sys.argv))
