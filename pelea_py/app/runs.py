"""The runs folder: which run is live, and old runs pruned so that ``runs/`` does not grow forever."""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path
from typing import Any

#: How many finished run folders a runs folder keeps (``PELEA_KEEP_RUNS`` overrides it).
KEEP_RUNS = 50
_RUN_FOLDER = re.compile(r"^\d{8}-\d{6}-.+-\d+$")


#: The type of each field ``current-run.json`` holds; a run's launcher writes them all.
_TYPES = {"pid": int, "domain_id": int, "session": str, "run_dir": str}


_NAME_TOKEN = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def as_namespace(text: str) -> str | None:
    """``text`` as the absolute ROS namespace a session's nodes get (``room1`` -> ``/room1``, levels
    joined by /), or None if it is none: each level letters, digits and _, starting with a letter."""
    parts = text.strip("/").split("/")
    if not text.strip("/") or not all(_NAME_TOKEN.fullmatch(part) for part in parts):
        return None
    return "/" + "/".join(parts)


def current_run_file(runs_root: Path, namespace: str = "") -> Path:
    """Where the live run of a namespace is said: ``current-run.json``, or ``current-run.room1.json``
    for the session under ``/room1`` (several sessions run from one runs folder, one per namespace)."""
    slug = namespace.strip("/").replace("/", ".")
    return runs_root / (f"current-run.{slug}.json" if slug else "current-run.json")


def current_run(runs_root: Path, complete: bool = True, namespace: str = "") -> dict[str, Any] | None:
    """The live session of a runs folder (of one namespace), or None: no file, a corrupt one (a field
    missing or of the wrong type), or a launcher that is gone. ``complete=False`` asks only which run
    folder is live (its pid and folder), for what must never remove it."""
    return _live(current_run_file(runs_root, namespace), complete)


def _live(path: Path, complete: bool) -> dict[str, Any] | None:
    try:
        run = json.loads(path.read_text())
    except (OSError, ValueError, RecursionError):
        return None
    required = _TYPES if complete else ("pid", "run_dir")
    if not isinstance(run, dict) or any(key not in run for key in required):
        return None
    if any(key in run and type(run[key]) is not kind for key, kind in _TYPES.items()):
        return None
    return run if launcher_alive(run["pid"]) else None


def launcher_alive(pid: int) -> bool:
    """Whether ``pid`` is a live process other than init (a pid of 0 or 1 names no launcher)."""
    if pid <= 1:
        return False
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    return True


def prune_runs(runs_root: Path, keep: int | None = None, spare: Path | None = None) -> list[str]:
    """Remove the oldest run folders beyond ``keep``; never the live run's nor ``spare``."""
    if keep is None:
        given = os.environ.get("PELEA_KEEP_RUNS", "")
        keep = int(given) if given.isdigit() else KEEP_RUNS
    lives = [_live(path, complete=False) for path in runs_root.glob("current-run*.json")]
    protected = {Path(live["run_dir"]).name for live in lives if live}
    if spare is not None:
        protected.add(spare.name)
    folders = sorted(p for p in runs_root.iterdir() if p.is_dir() and _RUN_FOLDER.match(p.name))
    removed = []
    for folder in folders[: max(0, len(folders) - keep)]:
        if folder.name not in protected:
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder.name)
    return removed
