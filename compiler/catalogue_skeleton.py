"""Skeleton highToLow / lowToHigh catalogues: identity mappings, ready to edit.

The paper leaves these files to future work; emitting them means a new use
case runs in simulation at once and the engineer only edits what differs on
the real robot (see docs/catalogues.md).
"""

from __future__ import annotations

from compiler.yaml_text import dump

HEADER_HIGH = "# highToLow catalogue: each plan action -> the robot commands that perform it.\n"
HEADER_LOW = "# lowToHigh catalogue: each sensor reading -> the predicate it makes true.\n"


def high_to_low(domain_name: str, robot_actions: dict[str, list[str]]) -> str:
    """One identity entry per action the robot performs (the restorers are not the robot's)."""
    actions = {
        name: {"parameters": params, "commands": [{"command": name, "args": [f"{{{n}}}" for n in params]}]}
        for name, params in robot_actions.items()
    }
    body = {"format": 1, "domain": domain_name, "default": "identity", "actions": actions}
    return HEADER_HIGH + dump(body)


def low_to_high(domain_name: str, sensed: dict[str, int]) -> str:
    predicates = {name: {"reading": name, "arity": arity} for name, arity in sensed.items()}
    body = {"format": 1, "domain": domain_name, "default": "identity", "predicates": predicates}
    return HEADER_LOW + dump(body)
