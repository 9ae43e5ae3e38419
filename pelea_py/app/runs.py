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


def current_run(runs_root: Path) -> dict[str, Any] | None:
    """The live session of a runs folder, or None: no file, a corrupt one, or a launcher that is gone."""
    try:
        run = json.loads((runs_root / "current-run.json").read_text())
        os.kill(int(run["pid"]), 0)
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return run if isinstance(run, dict) else None


def prune_runs(runs_root: Path, keep: int | None = None, spare: Path | None = None) -> list[str]:
    """Remove the oldest run folders beyond ``keep``; never the live run's nor ``spare``."""
    if keep is None:
        given = os.environ.get("PELEA_KEEP_RUNS", "")
        keep = int(given) if given.isdigit() else KEEP_RUNS
    live = current_run(runs_root)
    protected = {Path(live["run_dir"]).name} if live and live.get("run_dir") else set()
    if spare is not None:
        protected.add(spare.name)
    folders = sorted(p for p in runs_root.iterdir() if p.is_dir() and _RUN_FOLDER.match(p.name))
    removed = []
    for folder in folders[: max(0, len(folders) - keep)]:
        if folder.name not in protected:
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder.name)
    return removed
