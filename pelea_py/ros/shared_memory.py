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


#: Fast DDS's port numbers: each domain has 250 of its own, from 7400 (the RTPS well-known ports).
PORT_BASE, DOMAIN_GAIN = 7400, 250
_PORT = re.compile(r"^fastrtps_port(\d{1,5})$")


def mapped_files(directory: Path = SHM) -> set[str]:
    """The files of ``directory`` some process of this machine has mapped into memory (from
    ``/proc/*/maps``; a process whose map this user cannot read counts nothing)."""
    prefix = f"{directory}/"
    found: set[str] = set()
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            with open(entry / "maps", encoding="utf-8", errors="replace") as maps:
                for line in maps:
                    if prefix in line:
                        found.add(line.split(None, 5)[-1].strip())
        except OSError:
            continue
    return found


def readerless_ports(domain_id: int, directory: Path = SHM, min_age: float = MIN_AGE) -> list[Path]:
    """The dead port files of a domain: ``fastrtps_portN`` (and its ``sem.fastrtps_portN_mutex``) that
    no participant reads from — no ``_el``/``_sl`` lock file beside it (Fast DDS locks one for as long as
    a participant reads from the port) — and that no process has mapped. A writer holds no lock but keeps
    the port mapped: a port a live writer (the editor, ``pelea echo``, a bench) still writes to is kept,
    since a reader that comes back on that port number opens the same file and hears it again. The
    files of a port whose reader and writers are all gone were left after normal runs. Only the given
    domain's: another domain may be another user's live ROS."""
    low = PORT_BASE + DOMAIN_GAIN * domain_id
    try:
        names = set(os.listdir(directory))
    except OSError:
        return []
    found: list[Path] = []
    now = time.time()
    mapped: set[str] | None = None
    for name in sorted(names):
        match = _PORT.match(name)
        if match is None or not low <= int(match.group(1)) < low + DOMAIN_GAIN:
            continue
        if f"{name}_el" in names or f"{name}_sl" in names:
            continue
        mapped = mapped_files(directory) if mapped is None else mapped  # read once, and only when needed
        if str(directory / name) in mapped or str(directory / f"sem.{name}_mutex") in mapped:
            continue
        path = directory / name
        try:
            if now - path.stat().st_mtime < min_age:
                continue  # a reader may be creating it now
        except OSError:
            continue
        found.append(path)
        if f"sem.{name}_mutex" in names:
            found.append(directory / f"sem.{name}_mutex")
    return found


def clean_domain(domain_id: int, directory: Path = SHM, min_age: float = MIN_AGE) -> int:
    """Remove the port files of ``domain_id`` that no reader holds (see :func:`readerless_ports`)."""
    removed = 0
    for path in readerless_ports(domain_id, directory, min_age):
        with contextlib.suppress(OSError):
            path.unlink()
            removed += not path.name.startswith("sem.")
    return removed
