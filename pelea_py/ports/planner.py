"""The planner port: what decision support needs of a planner, and the registry that names them.

A planner plans from a state of the session's task and says what it found
(:class:`PlanOutcome`: the steps, or why there are none, with its name and time).
Planners are named, as unified-planning's engine factory names its engines:
``kairos`` plans in-process through Kairos' own API; any other name is one of
unified-planning's engines (``enhsp-opt``, ``fast-downward``, …). Decision
support asks for a chain of names (``decision_support.planner``, ``auto`` by
default) and the chain tries them in turn (:mod:`pelea_py.planners.chain`).

A new planner plugs in with :meth:`PlannerRegistry.register` — a name and the
``module:Class`` that makes it, imported only when a session asks for it (a
planner's imports can cost a node's start-up a second or more).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from pelea_py.core.payloads import Step
from pelea_py.core.state import WorldState
from pelea_py.ports.registry import load

if TYPE_CHECKING:
    from pelea_py.core.task import Task


@dataclass(frozen=True)
class PlanOutcome:
    """What one planner call produced, with the engine and the wall time it took."""

    steps: tuple[Step, ...] | None
    engine: str
    seconds: float
    status: str
    why: str = ""  # with no plan: the planner's own words on why (which goal can never be reached)

    @property
    def solved(self) -> bool:
        return self.steps is not None


class Planner(Protocol):
    """Plans from states of one task. ``plan`` never raises for a task it cannot solve: it says so in
    the outcome's status (``unsolvable_proven`` only when it has proven that no plan exists)."""

    name: str

    def plan(self, state: WorldState) -> PlanOutcome: ...

    def release(self) -> None:
        """Free what the last plan left behind (called once its answer is out)."""


@dataclass
class PlanningTask:
    """What a planner is made for: the session's PDDL pair, the time it may take, the task loaded
    in unified-planning when first needed (only planners that use unified-planning load it)."""

    domain: Path
    problem: Path
    timeout: float | None
    load_task: Callable[[], Task]


#: Makes a planner for a task, or None when it cannot read that task (the chain goes on without it).
PlannerFactory = Callable[[str, PlanningTask], "Planner | None"]


class PlannerRegistry:
    """Planner names -> the ``module:callable`` making them; a name not registered goes to ``others``."""

    def __init__(self, others: str) -> None:
        self._named: dict[str, str] = {}
        self._others = others

    def register(self, name: str, where: str) -> None:
        """``where``: ``package.module:Factory``, called as ``Factory(name, task)``."""
        self._named[name] = where

    def names(self) -> list[str]:
        return sorted(self._named)

    def create(self, name: str, task: PlanningTask) -> Planner | None:
        factory: PlannerFactory = load(self._named.get(name, self._others))
        return factory(name, task)


#: The planners a session can ask for by name: Kairos in-process; every other name is one of
#: unified-planning's engines.
PLANNERS = PlannerRegistry(others="pelea_py.planners.up_engines:EnginePlanner")
PLANNERS.register("kairos", "pelea_py.planners.kairos:KairosPlanner.for_task")
