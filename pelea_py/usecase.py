"""What the architecture knows about a use case beyond its PDDL.

The compiler writes ``usecase.yaml`` beside the PDDL files: which predicates
the robot senses, the islands, and each exogenous event with the facts it
makes true and false. The simulated robot applies events with it; monitoring
uses it to tell sensed facts from internal ones and to interrupt the nominal
flow. A plain PDDL pair without a model gets :func:`UseCaseInfo.plain`: every
predicate sensed, no events.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from pelea_py.state import GroundAtom, WorldState

CAN_CONTINUE: GroundAtom = ("can-continue",)


class UnknownEventError(ValueError):
    """An event name or argument list the use case does not define."""


@dataclass(frozen=True)
class EventSpec:
    """An exogenous event: parameters, facts it adds, fact patterns it deletes."""

    name: str
    params: tuple[tuple[str, str | None], ...]
    add: tuple[tuple[str, ...], ...]
    delete: tuple[tuple[str, ...], ...]
    corrective_actions: tuple[str, ...]

    def bind(self, args: list[str]) -> dict[str, str]:
        if len(args) != len(self.params):
            expected = " ".join(name for name, _ in self.params)
            raise UnknownEventError(
                f"event '{self.name}' takes {len(self.params)} argument(s) ({expected}), got {len(args)}"
            )
        return {f"?{name}": value for (name, _), value in zip(self.params, args)}


def _matches(pattern: tuple[str, ...], atom: GroundAtom, binding: dict[str, str]) -> bool:
    """A delete pattern matches an atom; a variable the event does not bind matches anything."""
    if len(pattern) != len(atom) or pattern[0] != atom[0]:
        return False
    for part, value in zip(pattern[1:], atom[1:]):
        if part.startswith("?"):
            if part in binding and binding[part] != value:
                return False
        elif part != value:
            return False
    return True


@dataclass(frozen=True)
class UseCaseInfo:
    """Sensed predicates, islands and events of the use case being run."""

    name: str
    sensed: frozenset[str] | None
    events: dict[str, EventSpec] = field(default_factory=dict)
    restorers: tuple[str, ...] = ()
    restoration_point_actions: tuple[str, ...] = ()

    @classmethod
    def plain(cls, name: str) -> UseCaseInfo:
        """A hand-written PDDL pair: the robot is assumed to sense every predicate."""
        return cls(name=name, sensed=None)

    @classmethod
    def load(cls, path: str | Path) -> UseCaseInfo:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
        events = {
            name: EventSpec(
                name=name,
                params=tuple((p["name"], p.get("type")) for p in spec.get("params", [])),
                add=tuple(tuple(a) for a in spec.get("add", [])),
                delete=tuple(tuple(d) for d in spec.get("delete", [])),
                corrective_actions=tuple(spec.get("corrective_actions", [])),
            )
            for name, spec in (data.get("events") or {}).items()
        }
        islands = data.get("islands") or []
        return cls(
            name=data["name"],
            sensed=frozenset(data.get("sensed", [])),
            events=events,
            restorers=tuple(i["restorer"] for i in islands),
            restoration_point_actions=tuple(a for i in islands for a in i["restoration_point_actions"]),
        )

    def is_sensed(self, predicate: str) -> bool:
        return self.sensed is None or predicate in self.sensed

    def event(self, name: str) -> EventSpec:
        if name not in self.events:
            known = ", ".join(sorted(self.events)) or "none"
            raise UnknownEventError(f"unknown event '{name}' for use case '{self.name}' (events: {known})")
        return self.events[name]

    def apply_event(self, state: WorldState, name: str, args: list[str]) -> WorldState:
        """The world after the event: its facts added, matching facts deleted."""
        spec = self.event(name)
        binding = spec.bind(args)
        added = {(a[0], *(binding.get(x, x) for x in a[1:])) for a in spec.add}
        deleted = {f for f in state.facts if any(_matches(p, f, binding) for p in spec.delete)}
        return state.with_changes(add=added, delete=deleted)


def interrupt_nominal_flow(state: WorldState) -> WorldState:
    """The paper's reaction to an exogenous event: ``(can-continue)`` no longer holds."""
    return state.with_changes(delete=[CAN_CONTINUE])
