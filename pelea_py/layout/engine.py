"""The diagram's layout outside the browser: the editor's own ``flow_layout.js`` and elkjs, run in an
embedded V8 (mini-racer), so that ``pelea draw`` and the editor give the same picture.

A diagram goes in as plain data (see ``flow_layout.js`` for its shape) and the positions of boxes,
groups, arrows and labels come back; nothing here knows what a state or an island is.
"""

from __future__ import annotations

import json
import threading
from importlib import resources
from typing import Any

from pelea_py.errors import PeleaError

HERE = resources.files("pelea_py.layout")
ENGINE_FILES = ("vendor/elk.bundled.js", "flow_layout.js")
# elkjs hands its work to a fake worker with setTimeout(..., 0); the embedded V8 has no event loop of
# its own, so a timer runs as a microtask (the layout itself is synchronous).
_PRELUDE = "var self = this; var window = this; var setTimeout = function (f) { Promise.resolve().then(f); return 0; };"
TIME_LIMIT_S = 60.0  # a diagram of a few hundred boxes takes well under a second


class LayoutError(PeleaError, RuntimeError):
    """The layout engine could not lay the diagram out."""


_context: Any = None
_lock = threading.Lock()


def _engine() -> Any:
    global _context
    if _context is None:
        from py_mini_racer import MiniRacer  # a V8 of its own: loaded only when a picture is drawn

        context = MiniRacer()
        context.eval(_PRELUDE)
        for name in ENGINE_FILES:
            context.eval(HERE.joinpath(name).read_text(encoding="utf-8"))
        _context = context
    return _context


def lay_out(diagram: dict[str, Any]) -> dict[str, Any]:
    """Positions for ``diagram``'s boxes (centres), groups (top-left, size) and arrows (points, label)."""
    with _lock:
        engine = _engine()
        promise = engine.eval(f"peleaFlowLayout(ELK, {json.dumps(diagram)}).then(r => JSON.stringify(r))")
        try:
            return json.loads(promise.get(timeout=TIME_LIMIT_S))
        except Exception as error:  # the engine's own message, whatever its type
            raise LayoutError(f"the layout engine failed: {error}") from error
