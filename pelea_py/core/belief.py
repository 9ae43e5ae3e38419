"""What monitoring believes, and the checks it makes after every action: the believed state, compared.

The believed state takes internal facts from the actions' effects (UP's
simulator) and sensed facts from the robot. After each action monitoring
compares what the plan predicted with what is sensed, and keeps the plan only if
its remaining steps still apply and still reach the goals. An exogenous event
(a sensed fact that only an event adds) removes ``(can-continue)``, so the new
plan goes through the corrective action and the island's restorer.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from pelea_py.core.payloads import Step
from pelea_py.core.state import GroundAtom, WorldState, atom_text
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow

if TYPE_CHECKING:
    from pelea_py.core.task import Task  # unified-planning: imported by whoever loads the task


@dataclass(frozen=True)
class Verdict:
    """What to do after looking at the world: go on with the plan, or ask for a new one."""

    keep_plan: bool
    reason: str = ""


def describe_differences(predicted: Iterable[GroundAtom], sensed: Iterable[GroundAtom]) -> list[str]:
    """``+(patient-left p1)`` sensed but not predicted, ``-(…)`` predicted but not sensed."""
    predicted, sensed = set(predicted), set(sensed)
    return [f"+{atom_text(a)}" for a in sorted(sensed - predicted)] + [
        f"-{atom_text(a)}" for a in sorted(predicted - sensed)
    ]


class Belief:
    """The believed state (:attr:`state`) and how what is sensed and predicted compares with it."""

    def __init__(self, task: Task, info: UseCaseInfo) -> None:
        self.task = task
        self.info = info
        self.state = task.initial_state()
        self.event_predicates = frozenset(a[0] for e in info.events.values() for a in e.add)

    def sensed_part(self, facts: Iterable[GroundAtom]) -> frozenset[GroundAtom]:
        """The sensed facts of the task among ``facts``: a real robot's sensors also report what the task
        has no fact for (a person's place, where the predicate wants a robot), which is no difference."""
        return frozenset(f for f in facts if self.info.is_sensed(f[0]) and self.task.is_fact(f))

    def merged(self, state: WorldState, sensed: Iterable[GroundAtom] | None) -> WorldState:
        """``state`` with its sensed facts replaced by what the robot reports."""
        if sensed is None:
            return state
        sensed = frozenset(a for a in sensed if self.task.is_fact(a))
        kept = frozenset(f for f in state.facts if not self.info.is_sensed(f[0]))
        return WorldState(kept | self.sensed_part(sensed), dict(state.values))

    def new_events(self, sensed: Iterable[GroundAtom]) -> list[GroundAtom]:
        """Event facts the robot reports that the belief did not hold yet."""
        return sorted(a for a in sensed if a[0] in self.event_predicates and a not in self.state.facts)

    def action_succeeded(self, name: str, args: Sequence[str], sensed: Iterable[GroundAtom] | None) -> list[str]:
        """Apply the action's effects, then the sensors; return the differences from the prediction."""
        predicted = self.task.apply(self.state, name, args)
        if predicted is None:
            self.state = self.merged(self.state, sensed)
            return [f"({' '.join([name, *args])}) was not applicable in the believed state"]
        self.state = self.merged(predicted, sensed)
        if sensed is None:
            return []
        return describe_differences(self.sensed_part(predicted.facts), self.sensed_part(sensed))

    def sensed(self, sensed: Iterable[GroundAtom]) -> list[str]:
        """Take the robot's sensed facts; return how they differ from what was believed."""
        sensed = frozenset(sensed)
        differences = describe_differences(self.sensed_part(self.state.facts), self.sensed_part(sensed))
        self.state = self.merged(self.state, sensed)
        return differences

    def interrupt(self) -> None:
        self.state = interrupt_nominal_flow(self.state)

    def remaining_plan_holds(self, steps: Sequence[Step]) -> Verdict:
        """Whether the rest of the plan still applies from the belief and reaches the goals."""
        state = self.state
        for name, args in steps:
            successor = self.task.apply(state, name, args)
            if successor is None:
                return Verdict(False, f"({' '.join([name, *args])}) would no longer apply")
            state = successor
        if not self.task.goals_hold(state):
            return Verdict(False, "the plan would end before the goals")
        return Verdict(True)

    def goals_hold(self) -> bool:
        return self.task.goals_hold(self.state)

