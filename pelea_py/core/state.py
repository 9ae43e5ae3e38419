"""States in plain Python values: what nodes believe, sense, predict and send.

A state is the set of true ground atoms (closed world) plus numeric fluent
values; an atom is a tuple ``(name, arg, ...)``. No planner types here, so the
translation nodes stay light.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

GroundAtom = tuple[str, ...]


def atom_text(atom: GroundAtom) -> str:
    """``("at", "p1", "gym")`` as ``(at p1 gym)``: the form users read and type."""
    return f"({' '.join(atom)})"


@dataclass(frozen=True)
class WorldState:
    """True ground atoms and numeric fluent values (everything else is false)."""

    facts: frozenset[GroundAtom]
    values: dict[GroundAtom, float] = field(default_factory=dict)

    def with_changes(
        self,
        add: Iterable[GroundAtom] = (),
        delete: Iterable[GroundAtom] = (),
        values: dict[GroundAtom, float] | None = None,
    ) -> WorldState:
        deleted = set(delete)
        facts = (self.facts - deleted) | set(add)
        return WorldState(frozenset(facts), {**self.values, **(values or {})})
