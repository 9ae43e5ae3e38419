"""Skeleton highToLow / lowToHigh catalogues: identity mappings, ready to edit.

The paper leaves these files to future work; emitting them means a new use
case runs in simulation at once and the engineer only edits what differs on
the real robot (see docs/catalogues.md).
"""

from __future__ import annotations

import yaml

from compiler.syntax import Domain

HEADER_HIGH = "# highToLow catalogue: each plan action -> the robot commands that perform it.\n"
HEADER_LOW = "# lowToHigh catalogue: each sensor reading -> the predicate it makes true.\n"


def high_to_low(domain: Domain) -> str:
    actions = {}
    for action in domain.actions:
        names = [p.lstrip("?") for p, _ in action.parameters]
        actions[action.name] = {
            "parameters": names,
            "commands": [{"command": action.name, "args": [f"{{{n}}}" for n in names]}],
        }
    body = {"format": 1, "domain": domain.name, "actions": actions}
    return HEADER_HIGH + yaml.safe_dump(body, sort_keys=False)


def low_to_high(domain_name: str, sensed: dict[str, int]) -> str:
    predicates = {name: {"reading": name, "arity": arity} for name, arity in sensed.items()}
    body = {"format": 1, "domain": domain_name, "predicates": predicates}
    return HEADER_LOW + yaml.safe_dump(body, sort_keys=False)
