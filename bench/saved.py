"""Where a benchmark's raw numbers go: ``bench/results/<name>-<date>.json``, the newest read by the report."""

from __future__ import annotations

import json
import time
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def save(name: str, results: dict) -> Path:
    """Write ``results`` as ``bench/results/NAME-YYYYmmdd-HHMMSS.json`` and say where."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}-{time.strftime('%Y%m%d-%H%M%S')}.json"
    path.write_text(json.dumps(results, indent=2))
    print(f"results: {path}")
    return path
