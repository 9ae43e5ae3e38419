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
from typing import TYPE_CHECKING

from compiler import vocabulary
from compiler.yaml_text import dump, load
from pelea_py.core.state import GroundAtom, WorldState
from pelea_py.errors import PeleaError

if TYPE_CHECKING:  # unified-planning is slow to import; the CLI reads use cases without it
    from pelea_py.core.task import Task

CAN_CONTINUE: GroundAtom = (vocabulary.CAN_CONTINUE,)


class UnknownEventError(PeleaError, ValueError):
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

    def check_objects(self, args: list[str], object_types: dict[str, list[str]]) -> None:
        """Each argument an object of the problem, of the parameter's type (a robot is not a patient)."""
        self.bind(args)
        for (name, type_), value in zip(self.params, args):
            if value not in object_types:
                known = ", ".join(sorted(object_types)) or "none"
                raise UnknownEventError(f"'{value}' is not an object of the running problem (objects: {known})")
            kinds = object_types[value]
            if type_ and type_ != "object" and kinds and type_ not in kinds:
                fitting = sorted(o for o, k in object_types.items() if type_ in k)
                raise UnknownEventError(
                    f"'{value}' is a {kinds[0]}, but event '{self.name}' takes a {type_} as ?{name}"
                    f" (a {type_}: {', '.join(fitting) or 'none in this problem'})"
                )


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
class ActionSpec:
    """A domain action as the robot sees it: the classical target's counter values are not the robot's."""

    parameters: tuple[str, ...]
    robot_parameters: tuple[str, ...]

    def robot_args(self, args: list[str]) -> list[str]:
        """The step's arguments for the robot's parameters, bound by name (a short step binds what it has)."""
        values = dict(zip(self.parameters, args))
        return [values[p] for p in self.robot_parameters if p in values]


@dataclass(frozen=True)
class IslandSpec:
    """An island as the run knows it: its restorer, where it restores to and how it goes on."""

    number: int
    name: str
    restorer: str
    restoration_point: str = ""
    after_an_event: str = "restarts"  # or "resumes turn, questions-asked": what the restorer leaves as it was


@dataclass(frozen=True)
class UseCaseInfo:
    """Sensed predicates, islands, events and robot-facing actions of the use case being run.

    ``actions`` and ``predicates`` are empty when nothing is known of the domain
    (then catalogues are taken as they are); ``bookkeeping`` names the
    architecture's own actions (restorers), which are never sent to the robot.
    """

    name: str
    sensed: frozenset[str] | None
    events: dict[str, EventSpec] = field(default_factory=dict)
    actions: dict[str, ActionSpec] = field(default_factory=dict)
    bookkeeping: frozenset[str] = frozenset()
    predicates: dict[str, int] = field(default_factory=dict)
    islands: tuple[IslandSpec, ...] = ()

    @classmethod
    def plain(cls, name: str) -> UseCaseInfo:
        """A hand-written PDDL pair: the robot is assumed to sense every predicate."""
        return cls(name=name, sensed=None)

    @classmethod
    def of_task(cls, name: str, task: Task) -> UseCaseInfo:
        """A hand-written PDDL pair: every predicate sensed, every action the robot's, no events."""
        problem = task.problem
        actions = {
            a.name: ActionSpec(tuple(p.name for p in a.parameters), tuple(p.name for p in a.parameters))
            for a in problem.actions
        }
        predicates = {f.name: f.arity for f in problem.fluents if f.type.is_bool_type()}
        return cls(name=name, sensed=None, actions=actions, predicates=predicates)

    def manifest(self) -> str:
        """The ``usecase.yaml`` text of a hand-written pair, so every node reads one kind of file."""
        body = {
            "format": 1,
            "name": self.name,
            "sensed": None,
            "predicates": self.predicates,
            "actions": {n: {"parameters": list(a.parameters), "robot_parameters": list(a.robot_parameters)}
                        for n, a in self.actions.items()},
            "bookkeeping": [],
        }
        return dump(body)

    @classmethod
    def load(cls, path: str | Path) -> UseCaseInfo:
        return cls.parse(Path(path).read_text(encoding="utf-8"))

    @classmethod
    def parse(cls, text: str) -> UseCaseInfo:
        """The compiler's ``usecase.yaml`` text (what :meth:`manifest` writes for a PDDL pair)."""
        data = load(text)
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
        sensed = data.get("sensed", [])
        return cls(
            name=data["name"],
            sensed=None if sensed is None else frozenset(sensed),
            events=events,
            actions={
                name: ActionSpec(tuple(spec["parameters"]), tuple(spec["robot_parameters"]))
                for name, spec in (data.get("actions") or {}).items()
            },
            bookkeeping=frozenset(data.get("bookkeeping") or ()),
            predicates=dict(data.get("predicates") or {}),
            islands=tuple(IslandSpec(int(i["number"]), str(i["name"]), str(i["restorer"]),
                                     str(i.get("restoration_point", "")), str(i.get("after_an_event", "restarts")))
                          for i in data.get("islands") or ()),
        )

    def robot_args(self, name: str, args: list[str]) -> list[str]:
        """What the robot is told of a step's arguments (all of them for an action not described)."""
        spec = self.actions.get(name)
        return spec.robot_args(args) if spec else list(args)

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
