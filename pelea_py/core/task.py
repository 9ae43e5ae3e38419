"""A PDDL task and its states, in plain Python values the nodes can send.

Every node needs to talk about states: monitoring believes one, the simulated
robot holds the true one, decision support plans from one. A state here is
a set of true ground atoms plus the values of numeric fluents, each atom a
tuple ``(name, arg, ...)``; unified-planning does the semantics (reading the
PDDL, applying actions, checking goals), never hand-written code.
"""

from __future__ import annotations

from collections.abc import Iterable
from fractions import Fraction
from pathlib import Path

from pelea_py.core.deferred_imports import defer_configspace

defer_configspace()  # before unified-planning is imported: most of its import time spared

from unified_planning.engines.compilers.grounder import GrounderHelper  # noqa: E402
from unified_planning.engines.sequential_simulator import UPSequentialSimulator  # noqa: E402
from unified_planning.environment import Environment  # noqa: E402
from unified_planning.io import PDDLReader  # noqa: E402
from unified_planning.model import Problem, UPState  # noqa: E402
from unified_planning.plans import ActionInstance  # noqa: E402
from unified_planning.shortcuts import get_environment  # noqa: E402

from pelea_py.core.state import GroundAtom, WorldState  # noqa: E402

get_environment().credits_stream = None

def _key(fluent_expression) -> GroundAtom:
    return (fluent_expression.fluent().name, *(str(a.object().name) for a in fluent_expression.args))


def _number(value) -> float:
    constant = value.constant_value()
    return float(Fraction(constant)) if not isinstance(constant, float) else constant


class _DynamicWorldSimulator(UPSequentialSimulator):
    """UP's simulator without folding "static" fluents into the grounded actions.

    UP treats a fluent no action changes as a constant of the initial state. On a
    robot such facts still change (the sensors report them, events happen), so
    the simulator must read them from each state instead.
    """

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem, error_on_failed_checks=False)
        self._grounder = GrounderHelper(problem, prune_actions=False)


#: Successors remembered by :meth:`Task.apply` (states are immutable values).
RECENT_APPLIES = 16


class Task:
    """One loaded domain/problem pair, with UP doing the semantics."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self._fluents = {_key(f): f for f in problem.initial_values}
        self._simulator = _DynamicWorldSimulator(problem)
        self._recent: dict[tuple, WorldState | None] = {}

    @classmethod
    def from_files(cls, domain: str | Path, problem: str | Path, environment: Environment | None = None) -> Task:
        return cls(PDDLReader(environment=environment).parse_problem(str(domain), str(problem)))

    @classmethod
    def from_texts(cls, domain: str, problem: str) -> Task:
        """The pair as the compiler wrote it, before any file exists (``pelea check`` plans in memory)."""
        return cls(PDDLReader().parse_problem_string(domain, problem))

    def object_types(self) -> dict[str, list[str]]:
        """Each object's type and the types above it (empty for an untyped domain)."""
        types: dict[str, list[str]] = {}
        for obj in self.problem.all_objects:
            chain, kind = [], obj.type
            while kind is not None and kind.is_user_type():
                chain.append(kind.name)
                kind = kind.father
            types[obj.name] = chain
        return types

    def is_fact(self, atom: GroundAtom) -> bool:
        fluent = self._fluents.get(atom)
        return fluent is not None and fluent.fluent().type.is_bool_type()

    def initial_state(self) -> WorldState:
        return self._from_up(self.problem.initial_values)

    def _from_up(self, values: dict) -> WorldState:
        facts, numbers = set(), {}
        for fluent, value in values.items():
            key = _key(fluent)
            if fluent.fluent().type.is_bool_type():
                if value.bool_constant_value():
                    facts.add(key)
            else:
                numbers[key] = _number(value)
        return WorldState(frozenset(facts), numbers)

    def _to_up(self, state: WorldState) -> dict:
        manager = self.problem.environment.expression_manager
        values = {}
        for key, fluent in self._fluents.items():
            if fluent.fluent().type.is_bool_type():
                values[fluent] = manager.Bool(key in state.facts)
            else:
                values[fluent] = manager.Real(Fraction(state.values.get(key, 0)))
        return values

    def action_instance(self, name: str, args: Iterable[str]) -> ActionInstance:
        action = self.problem.action(name)
        objects = tuple(self.problem.object(a) for a in args)
        return ActionInstance(action, objects)

    def applicable(self, state: WorldState, name: str, args: Iterable[str]) -> bool:
        return self._simulator.is_applicable(self._up_state(state), self.action_instance(name, args))

    def _up_state(self, state: WorldState) -> UPState:
        return UPState(self._to_up(state), self.problem)

    def apply(self, state: WorldState, name: str, args: Iterable[str]) -> WorldState | None:
        """The successor state, or None when the action is not applicable in ``state``.

        The last few are remembered: monitoring predicts an action's outcome when it authorizes
        it and applies the same action to the same belief when its result comes.
        """
        key = (state.facts, tuple(sorted(state.values.items())), name, tuple(args))
        if key in self._recent:
            return self._recent[key]
        found = self._simulator.apply(self._up_state(state), self.action_instance(name, key[3]))
        successor = None if found is None else self._from_up({f: found.get_value(f) for f in self._fluents.values()})
        self._recent[key] = successor
        while len(self._recent) > RECENT_APPLIES:
            del self._recent[next(iter(self._recent))]
        return successor

    def reaches_goals(self, state: WorldState, steps: Iterable[tuple[str, Iterable[str]]]) -> bool:
        """Whether ``steps`` apply one after the other from ``state`` and end where the goals hold."""
        current = self._up_state(state)
        for name, args in steps:
            try:
                current = self._simulator.apply(current, self.action_instance(name, args))
            except Exception:  # an unknown action or object: not a plan for this task
                return False
            if current is None:
                return False
        return self._simulator.is_goal(current)

    def goals_hold(self, state: WorldState) -> bool:
        return self._simulator.is_goal(self._up_state(state))

    def problem_from(self, state: WorldState) -> Problem:
        """A copy of the problem whose initial state is ``state``: what replanning solves."""
        replanned = self.problem.clone()
        for fluent, value in self._to_up(state).items():
            replanned.set_initial_value(fluent, value)
        return replanned
