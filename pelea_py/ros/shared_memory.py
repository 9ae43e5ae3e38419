"""Fast DDS's shared-memory files left by a killed process: found and removed at the next start.

Every participant of a run talks to the others of this machine through shared
memory: segment files ``/dev/shm/fastrtps_<id>`` and port files
``fastrtps_port<N>`` (with ``sem.fastrtps_port<N>_mutex``), each beside a lock
file (``…_el`` or ``…_sl``) that its owner keeps locked while it lives. A process
that stops normally removes its own; one killed by SIGKILL (a launcher killed by
hand, a node killed in a test) cannot, and rmw_fastrtps keeps its shared-memory
transport on even when a profile turns the built-in transports off. So each
``pelea run`` first removes the files whose lock nobody holds — the rule of
eProsima's own ``fastdds shm clean`` — and only those older than a few seconds,
so a participant still creating its files is never touched. The launcher does the
same when it stops, for a node it had to kill (one slower than its stop grace on a
busy machine).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import re
import time
from pathlib import Path

SHM = Path("/dev/shm")
_LOCK = re.compile(r"^fastrtps_(port\d{1,5}|[0-9a-z]{16})_(el|sl)$")
#: A lock file younger than this may belong to a participant still setting up its segment.
MIN_AGE = 5.0


def _unlocked(path: Path) -> bool:
    """Whether no living process holds the lock file (taking it ourselves for a moment tells)."""
    try:
        with open(path, "ab") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
    except OSError:
        return False


def stale_files(directory: Path = SHM, min_age: float = MIN_AGE) -> list[Path]:
    """The files of every dead Fast DDS segment and port in ``directory``."""
    try:
        names = os.listdir(directory)
    except OSError:
        return []
    stale: list[Path] = []
    now = time.time()
    for name in names:
        match = _LOCK.match(name)
        if match is None:
            continue
        lock = directory / name
        try:
            old = now - lock.stat().st_mtime >= min_age
        except OSError:
            continue
        if not old or not _unlocked(lock):
            continue
        base = f"fastrtps_{match.group(1)}"
        stale += [lock, directory / base]
        if match.group(1).startswith("port"):
            stale.append(directory / f"sem.{base}_mutex")
    return stale


def clean_stale(directory: Path = SHM, min_age: float = MIN_AGE) -> int:
    """Remove what :func:`stale_files` finds; returns how many dead segments and ports were removed."""
    removed = 0
    for path in stale_files(directory, min_age):
        with contextlib.suppress(OSError):  # another run cleaning at the same moment, or not ours to remove
            path.unlink()
            removed += path.name.endswith(("_el", "_sl"))
    return removed
