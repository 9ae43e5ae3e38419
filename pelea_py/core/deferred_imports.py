"""Deferring an import unified-planning makes but pelea never uses, so that nodes start sooner.

unified-planning's ``engines`` package imports ConfigSpace only to name what
``Engine.get_configuration_space()`` returns (for tuning engine parameters), and
ConfigSpace imports scipy.stats: most of the time it takes a node to import
unified-planning (docs/performance.md). Installed before unified-planning is first imported, this
stand-in module gives unified-planning a ``ConfigurationSpace`` that imports the
real ConfigSpace the first time anything uses it, and puts the real module in
its place then; until then nothing is imported.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

NAME = "ConfigSpace"


def _real() -> types.ModuleType:
    if isinstance(sys.modules.get(NAME), _Deferred):
        del sys.modules[NAME]
    return importlib.import_module(NAME)  # the real package, from now on for everyone


class _DeferredConfigurationSpace:
    """Stands for ``ConfigSpace.ConfigurationSpace`` until one is made."""

    def __new__(cls, *args: Any, **kwargs: Any) -> Any:
        return _real().ConfigurationSpace(*args, **kwargs)


class _Deferred(types.ModuleType):
    def __getattr__(self, name: str) -> Any:
        if name == "ConfigurationSpace":
            return _DeferredConfigurationSpace
        if name.startswith("__"):  # the import system asking about the module: not a use of it
            raise AttributeError(name)
        return getattr(_real(), name)


def defer_configspace() -> None:
    """Install the stand-in, unless ConfigSpace (or unified-planning) is already imported."""
    if NAME not in sys.modules and "unified_planning.engines" not in sys.modules:
        sys.modules[NAME] = _Deferred(NAME)
