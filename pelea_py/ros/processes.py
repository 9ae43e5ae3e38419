"""Finding and stopping the processes a process left behind (Linux ``/proc``).

unified-planning starts each planner in a session of its own, so neither a
node's process group nor SIGTERM to the node reaches it. A node therefore stops
its own children when it stops, and the launcher — the nodes' subreaper — stops
whatever is handed to it after a node died without that chance. And a node
ends even when its launcher was killed and stopping hangs (:class:`ExitGuard`).
"""

from __future__ import annotations

import contextlib
import ctypes
import faulthandler
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Mapping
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


#: The variable in which the launcher tells its nodes its pid (see :func:`launcher_pid`).
LAUNCHER_PID_VARIABLE = "PELEA_LAUNCHER_PID"
#: Exit code of a node the exit guard had to end (128 + SIGTERM, as if the signal had ended it).
GUARD_EXIT = 143
#: Seconds the exit guard may go without looking before the watchdog ends the process (a stall).
STALL_LIMIT = 20.0
#: Seconds the watchdog leaves the guard, after its grace, to end a stopping process the gentle way.
LAST_MARGIN = 2.0


class ExitGuard:
    """A node always ends once its launcher is gone or its stop has begun, even if stopping hangs.

    The second line behind ``PR_SET_PDEATHSIG`` and rclpy's SIGTERM handler: a thread
    notices a parent that is no longer ours (reparented: the launcher died without
    passing on the signal) and asks for the normal stop; if the process is still
    there ``grace`` seconds after a stop began — a planner call or a DDS teardown that
    does not return — it writes every thread's stack to the node's log (to know where),
    stops its own children and exits at once.

    That thread needs the interpreter lock, and a call into C that keeps it (or a
    ``stopping`` check stuck on a lock) would silence it. So each look also re-arms
    :mod:`faulthandler`'s watchdog, a C thread that needs no lock: if the guard has
    not looked again within ``stall_limit`` seconds — or a begun stop is still going
    ``grace`` + ``LAST_MARGIN`` seconds later — it writes the stacks and ends the
    process (exit code 1), without stopping its children.
    """

    def __init__(self, parent: int | None, stopping: Callable[[], bool], request_stop: Callable[[], None],
                 grace: float = 5.0, period: float = 0.25, stall_limit: float = STALL_LIMIT) -> None:
        self.parent = parent
        self.stopping = stopping
        self.request_stop = request_stop
        self.grace = grace
        self.period = period
        self.stall_limit = stall_limit
        self.stop_seen: float | None = None
        self.last_armed = False

    def start(self) -> threading.Thread:
        thread = threading.Thread(target=self._watch, name="pelea-exit-guard", daemon=True)
        thread.start()
        return thread

    def _watch(self) -> None:
        while True:
            with contextlib.suppress(Exception):  # the guard itself must never stop watching
                self.check(time.monotonic())
                self.arm_watchdog()
            time.sleep(self.period)

    def arm_watchdog(self) -> None:
        """Push the lock-free watchdog's deadline on while all is well; once a stop began, set it last."""
        if self.stop_seen is None:
            faulthandler.dump_traceback_later(self.stall_limit, exit=True, file=sys.stderr)
        elif not self.last_armed:
            faulthandler.dump_traceback_later(self.grace + LAST_MARGIN, exit=True, file=sys.stderr)
            self.last_armed = True

    def check(self, now: float) -> None:
        """One look: ask for the stop if the launcher is gone; end the process if the stop overran."""
        if self.stop_seen is None:
            if self.parent is not None and os.getppid() != self.parent:
                self.stop_seen = now  # first: saying so may fail (a full disk), the stop must not
                with contextlib.suppress(OSError):
                    print(f"the launcher (pid {self.parent}) is gone: stopping", file=sys.stderr, flush=True)
                self.request_stop()
            elif self.stopping():
                self.stop_seen = now
            return
        if now - self.stop_seen >= self.grace:
            try:  # saying where it hung, and stopping its children, may fail (a full disk): the exit may not
                print(f"still running {self.grace:g} s after the stop began: ending now; where each thread was:",
                      file=sys.stderr, flush=True)
                faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
                stop_children(grace=0.2)
            finally:
                os._exit(GUARD_EXIT)


def launcher_pid(environ: Mapping[str, str] = os.environ) -> int | None:
    """The pid of the launcher that started this process (``PELEA_LAUNCHER_PID``), or None if run by hand."""
    value = environ.get(LAUNCHER_PID_VARIABLE, "")
    return int(value) if value.isdigit() else None
