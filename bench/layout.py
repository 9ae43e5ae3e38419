"""The diagram's layout as a user waits for it: the layout engine (ELK in an embedded V8, what
``pelea draw`` and the editor run on a model without positions) beside a model whose positions are
written in it (the boxes only spread apart), for every shipped flow, in the same run.

The engine's figure is one whole layout (every level tried both ways, see
``pelea_py/layout/flow_layout.js``): what the editor waits for after an edit that changes a box or an
arrow, before the diagram moves. ``python -m bench.layout`` writes ``bench/results/layout-*.json``.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from bench.saved import save
from pelea_py.app.preflight import SCENARIOS
from pelea_py.layout import engine
from pelea_py.report import drawing

TARGET_MS = 500.0  # an edit's redraw, at p50, on every shipped flow


def _ms(samples: list[float]) -> dict:
    return {"median_ms": round(statistics.median(samples), 1), "max_ms": round(max(samples), 1)}


def _diagram(model: Path) -> dict:
    """The diagram pelea draw gives the engine for ``model``'s flow."""
    seen: list[dict] = []
    original = drawing.lay_out
    drawing.lay_out = lambda diagram: seen.append(diagram) or original(diagram)
    try:
        drawing.panels(model)
    finally:
        drawing.lay_out = original
    return seen[0]


def _by_hand(model: Path) -> drawing.Panel:
    """The flow drawn from positions written in the model (where the engine put them)."""
    flow = drawing.panels(model)[0]
    for box in flow.boxes.values():
        box.x, box.y = round(box.x), round(box.y)
    return flow


def run(repetitions: int = 15) -> dict:
    started = time.perf_counter()
    engine.lay_out({"boxes": [], "groups": [], "arrows": []})
    rows = {"engine_start_ms": round((time.perf_counter() - started) * 1000, 1), "flows": []}
    for model in sorted(SCENARIOS.glob("*/model.xml")):
        diagram, flow = _diagram(model), _by_hand(model)
        by_engine, by_hand = [], []
        for _ in range(repetitions):  # alternated, so that a busy moment costs both alike
            started = time.perf_counter()
            engine.lay_out(diagram)
            by_engine.append((time.perf_counter() - started) * 1000)
            started = time.perf_counter()
            drawing._spread(flow)
            by_hand.append((time.perf_counter() - started) * 1000)
        rows["flows"].append({"scenario": model.parent.name, "boxes": len(diagram["boxes"]),
                              "groups": len(diagram["groups"]), "arrows": len(diagram["arrows"]),
                              "engine": _ms(by_engine), "by_hand": _ms(by_hand)})
        print(f"layout {model.parent.name:15} engine p50 {rows['flows'][-1]['engine']['median_ms']:7.1f} ms, "
              f"positions written {rows['flows'][-1]['by_hand']['median_ms']:5.2f} ms")
    return rows


def main() -> int:
    repetitions = 5 if "--quick" in sys.argv else 15
    save("layout", {"date": time.strftime("%Y-%m-%d %H:%M:%S"), "repetitions": repetitions,
                    "target_ms": TARGET_MS, **run(repetitions)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
