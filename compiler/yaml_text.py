"""YAML in and out through libyaml when PyYAML has it: the pure-Python emitter took most of a
large compilation's time writing the manifest and the catalogue skeleton (docs/performance.md)."""

from __future__ import annotations

from typing import Any

import yaml

_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def dump(body: Any) -> str:
    """Keys in the order given; short lists and mappings inline, as a person would write them."""
    return yaml.dump(body, Dumper=_DUMPER, sort_keys=False, default_flow_style=None, width=100, allow_unicode=True)


def load(text: str) -> Any:
    return yaml.load(text, Loader=_LOADER)


def compose(text: str) -> yaml.Node | None:
    """The YAML node tree, with the line of every key and item (for FILE:LINE messages)."""
    return yaml.compose(text, Loader=_LOADER)
