"""Skeleton highToLow / lowToHigh catalogues: identity mappings, ready to edit.

The paper leaves these files to future work; emitting them means a new use
case runs in simulation at once and the engineer only edits what differs on
the real robot (see docs/catalogues.md).
"""

from __future__ import annotations

import hashlib
import re

from compiler.yaml_text import dump

HEADER_HIGH = "# highToLow catalogue: each plan action -> the robot commands that perform it.\n"
HEADER_LOW = "# lowToHigh catalogue: each sensor reading -> the predicate it makes true.\n"
#: The second line of a skeleton: what it was written as, so that a new compilation can tell a
#: skeleton nobody touched (rewritten for the model as it is now) from one edited (kept as it is).
_STAMP = "# Written by pelea compile ({fingerprint}); rewritten at each compile until you edit it, then kept.\n"
_STAMPED = re.compile(r"\A([^\n]*\n)# Written by pelea compile \(([0-9a-f]{16})\)[^\n]*\n")


def _fingerprint(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def _stamped(header: str, body: dict) -> str:
    text = dump(body)
    return header + _STAMP.format(fingerprint=_fingerprint(header + text)) + text


def unedited(text: str) -> bool:
    """Whether ``text`` is a skeleton exactly as pelea compile wrote it: no line changed since but
    the stamp's own, whose words after the fingerprint are not the user's to change."""
    stamp = _STAMPED.match(text)
    return stamp is not None and stamp.group(2) == _fingerprint(stamp.group(1) + text[stamp.end():])


def high_to_low(domain_name: str, robot_actions: dict[str, list[str]]) -> str:
    """One identity entry per action the robot performs (the restorers are not the robot's)."""
    actions = {
        name: {"parameters": params, "commands": [{"command": name, "args": [f"{{{n}}}" for n in params]}]}
        for name, params in robot_actions.items()
    }
    body = {"format": 1, "domain": domain_name, "default": "identity", "actions": actions}
    return _stamped(HEADER_HIGH, body)


def low_to_high(domain_name: str, sensed: dict[str, int]) -> str:
    predicates = {name: {"reading": name, "arity": arity} for name, arity in sensed.items()}
    body = {"format": 1, "domain": domain_name, "default": "identity", "predicates": predicates}
    return _stamped(HEADER_LOW, body)
