"""The use-case model, in the paper's vocabulary (section 4).

These classes hold what the domain expert drew: objects and types, facts with
their category, partial states, actions, loops, islands, exogenous events and
problems. They carry the source line of every element so that later checks can
point at it. Nothing here knows PDDL; :mod:`compiler.formalize` does.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

from compiler.errors import SourceRef


class FactKind(str, Enum):
    """The paper's fact categories: sensed and internal are dynamic."""

    SENSED = "sensed"
    INTERNAL = "internal"
    STATIC = "static"


@dataclass(frozen=True)
class Parameter:
    """A typed slot of a predicate or function signature (type None: untyped)."""

    name: str
    type: str | None


@dataclass(frozen=True)
class Signature:
    """A predicate or numeric function declared by the expert."""

    name: str
    params: tuple[Parameter, ...]
    kind: FactKind
    persistent: bool
    where: SourceRef

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True)
class Fact:
    """A (possibly negated) predicate instance; args are ``?vars`` or objects."""

    predicate: str
    args: tuple[str, ...]
    where: SourceRef
    negated: bool = False


@dataclass(frozen=True)
class NumericEffect:
    """``increase`` / ``decrease`` / ``assign`` of a function by a constant."""

    op: str
    function: str
    args: tuple[str, ...]
    value: float
    where: SourceRef


@dataclass(frozen=True)
class Effects:
    """The explicit effects of an action (paper: not taken from the next state)."""

    add: tuple[Fact, ...] = ()
    delete: tuple[Fact, ...] = ()
    numeric: tuple[NumericEffect, ...] = ()


@dataclass(frozen=True)
class State:
    """A partial state: the facts that must hold; the precondition of its actions."""

    id: str
    facts: tuple[Fact, ...]
    where: SourceRef
    island: int | None = None
    enabling: Fact | None = None


@dataclass(frozen=True)
class Action:
    """A nominal-flow action connecting ``source`` to ``target`` (None: open end)."""

    name: str
    source: str
    target: str | None
    effects: Effects
    where: SourceRef
    island: int | None = None
    enabling: Fact | None = None


@dataclass(frozen=True)
class Island:
    """An interaction phase; its restoration point is where recovery restarts."""

    number: int
    name: str
    restoration_point: str
    where: SourceRef


@dataclass(frozen=True)
class ForLoop:
    """A loop over an internal counter: iterate while ``counter < bound``."""

    state: str
    counter: str
    counter_args: tuple[str, ...]
    bound: str
    bound_args: tuple[str, ...]
    last: str
    exit: str
    where: SourceRef


@dataclass(frozen=True)
class WhileLoop:
    """A loop over a sensed fact: iterate until ``until`` is sensed true."""

    state: str
    until: Fact
    exit: str
    where: SourceRef


@dataclass(frozen=True)
class CorrectiveAction:
    """An action of an exogenous-event tab; it adds ``(restore-action)``."""

    name: str
    preconditions: tuple[Fact, ...]
    effects: Effects
    where: SourceRef


@dataclass(frozen=True)
class ExogenousEvent:
    """An incident outside the nominal flow, with the facts it makes true/false."""

    name: str
    params: tuple[Parameter, ...]
    adds: tuple[Fact, ...]
    deletes: tuple[Fact, ...]
    corrective_actions: tuple[CorrectiveAction, ...]
    where: SourceRef


@dataclass(frozen=True)
class InitialValue:
    """A numeric function's value in a problem's initial state."""

    function: str
    args: tuple[str, ...]
    value: float
    where: SourceRef


@dataclass(frozen=True)
class ProblemObject:
    name: str
    type: str | None
    where: SourceRef


@dataclass(frozen=True)
class Problem:
    """Objects, initial state and goals of one session to plan for."""

    name: str
    objects: tuple[ProblemObject, ...]
    init_facts: tuple[Fact, ...]
    init_values: tuple[InitialValue, ...]
    goals: tuple[Fact, ...]
    where: SourceRef


@dataclass(frozen=True)
class TypeDecl:
    name: str
    parent: str | None
    where: SourceRef


@dataclass
class UseCase:
    """Everything one model file defines."""

    name: str
    file: str
    types: tuple[TypeDecl, ...]
    predicates: dict[str, Signature]
    functions: dict[str, Signature]
    states: dict[str, State]
    actions: tuple[Action, ...]
    islands: tuple[Island, ...]
    for_loops: tuple[ForLoop, ...]
    while_loops: tuple[WhileLoop, ...]
    events: tuple[ExogenousEvent, ...]
    problems: tuple[Problem, ...]
    start: str | None
    where: SourceRef
    type_parents: dict[str, str | None] = field(default_factory=dict)
    start_where: SourceRef | None = None  # the <workflow> that names the start

    @property
    def typed(self) -> bool:
        return bool(self.types)

    @property
    def has_recovery(self) -> bool:
        """Whether the paper's flags are needed: any island or exogenous event."""
        return bool(self.islands or self.events)

    @cached_property
    def _actions_by_name(self) -> dict[str, Action]:
        return {a.name: a for a in reversed(self.actions)}

    @cached_property
    def _actions_by_source(self) -> dict[str, list[Action]]:
        by_source: dict[str, list[Action]] = {}
        for action in self.actions:
            by_source.setdefault(action.source, []).append(action)
        return by_source

    @cached_property
    def _actions_by_island(self) -> dict[int | None, list[Action]]:
        by_island: dict[int | None, list[Action]] = {}
        for action in self.actions:
            by_island.setdefault(action.island, []).append(action)
        return by_island

    def action(self, name: str) -> Action | None:
        """The first action of that name (indexes keep compiling linear in the model's size)."""
        return self._actions_by_name.get(name)

    def actions_from(self, state: str) -> list[Action]:
        return self._actions_by_source.get(state, [])

    def actions_in(self, island: int) -> list[Action]:
        return self._actions_by_island.get(island, [])

    def ground_args(self, signature: Signature, problem: Problem) -> Iterator[tuple[str, ...]]:
        """Every argument tuple of ``signature`` over the problem's objects (each of its slot's type)."""
        slots = [[o.name for o in problem.objects if self.is_subtype(o.type, param.type)] for param in signature.params]
        return itertools.product(*slots)

    def is_subtype(self, child: str | None, ancestor: str | None) -> bool:
        """True when ``child`` is ``ancestor`` or below it (None is ``object``)."""
        if ancestor is None or ancestor == "object":
            return True
        seen: set[str] = set()
        while child is not None and child not in seen:
            if child == ancestor:
                return True
            seen.add(child)
            child = self.type_parents.get(child)
        return False
