"""What both ports' registries share: a ``package.module:Attribute.path`` named, imported only when asked for.

A planner or a driver can cost a node a second of imports; a registry names it as text
and loads it only when a session chooses it.
"""

from __future__ import annotations

import importlib
from typing import Any


def load(where: str) -> Any:
    """The object ``where`` names (``pelea_py.planners.kairos:KairosPlanner.for_task``), imported now."""
    module, _, attribute = where.partition(":")
    found: Any = importlib.import_module(module)
    for part in attribute.split("."):
        found = getattr(found, part)
    return found
