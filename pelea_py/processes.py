"""Finding and stopping the processes a process left behind (Linux ``/proc``).

unified-planning starts each planner in a session of its own, so neither a
node's process group nor SIGTERM to the node reaches it. A node therefore stops
its own children when it stops, and the launcher — the nodes' subreaper — stops
whatever is handed to it after a node died without that chance.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import time
from pathlib import Path

PR_SET_CHILD_SUBREAPER = 36


def children_of(parent: int, zombies: bool = False) -> list[int]:
    """The processes whose parent is ``parent`` (exited ones waiting to be reaped only if ``zombies``)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == parent and (zombies or fields[0] != "Z"):
            found.append(int(entry.name))
    return found


def kill_tree(pid: int, sig: int) -> None:
    """``sig`` to ``pid`` and, when it leads a process group (a planner's session), to that group."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        if os.getpgid(pid) == pid:
            os.killpg(pid, sig)
        else:
            os.kill(pid, sig)


def stop_children(grace: float = 0.5, keep: frozenset[int] = frozenset()) -> None:
    """SIGTERM the children of this process (but ``keep``), SIGKILL them after ``grace``; reap them.

    A child that dies hands its own children to a subreaper, so this goes round until none is left.
    """
    for _ in range(3):
        pending = [pid for pid in children_of(os.getpid(), zombies=True) if pid not in keep]
        if not pending:
            return
        for pid in pending:
            kill_tree(pid, signal.SIGTERM)
        deadline = time.monotonic() + grace
        while pending and time.monotonic() < deadline:
            pending = [pid for pid in pending if not _reaped(pid)]
            time.sleep(0.02)
        for pid in pending:
            kill_tree(pid, signal.SIGKILL)
            with contextlib.suppress(ChildProcessError):
                os.waitpid(pid, 0)


def _reaped(pid: int) -> bool:
    try:
        return os.waitpid(pid, os.WNOHANG)[0] == pid
    except ChildProcessError:
        return True


def become_subreaper() -> None:
    """A process whose parent dies is handed to this one, not to init, so that it can be stopped."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_CHILD_SUBREAPER, 1)
