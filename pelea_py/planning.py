"""Planning through unified-planning: engine choice, solving, plan validation.

Decision support and the tests share this module so that a plan the tests
accept is exactly a plan the running system would dispatch. unified-planning is
imported by the functions that use it, not here: decision support plans with
Kairos and loads unified-planning (~1.6 s) only if it has to fall back.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from unified_planning.model import Problem
    from unified_planning.plans import SequentialPlan

CLASSICAL_ENGINE = "fast-downward"
NUMERIC_ENGINE = "enhsp-opt"

PlanStep = tuple[str, tuple[str, ...]]


@dataclass(frozen=True)
class PlanOutcome:
    """What one planner call produced, with the engine and the wall time it took."""

    steps: tuple[PlanStep, ...] | None
    engine: str
    seconds: float
    status: str

    @property
    def solved(self) -> bool:
        return self.steps is not None


def engine_for(problem: Problem) -> str:
    """Fast Downward for classical problems, ENHSP when numeric fluents are involved."""
    kind = problem.kind
    numeric = kind.has_numeric_fluents() or kind.has_int_fluents() or kind.has_real_fluents()
    return NUMERIC_ENGINE if numeric else CLASSICAL_ENGINE


def steps_of(plan: SequentialPlan) -> tuple[PlanStep, ...]:
    return tuple((a.action.name, tuple(str(p.object().name) for p in a.actual_parameters)) for a in plan.actions)


def solve(problem: Problem, engine: str | None = None, timeout: float | None = None) -> PlanOutcome:
    """Plan with ``engine`` (or the one the problem's kind calls for) and validate the plan.

    The engines come from the problem's own UP environment, so a background
    thread with its own environment can plan beside the main one.
    """
    import pelea_py.world  # noqa: F401  (first: it defers an import of UP's and silences its credits banner)
    from unified_planning.engines import PlanGenerationResultStatus

    name = engine or engine_for(problem)
    started = time.perf_counter()
    with problem.environment.factory.OneshotPlanner(name=name) as planner:
        result = planner.solve(problem, timeout=timeout)
    seconds = time.perf_counter() - started
    solved = (PlanGenerationResultStatus.SOLVED_SATISFICING, PlanGenerationResultStatus.SOLVED_OPTIMALLY)
    if result.status not in solved or result.plan is None:
        return PlanOutcome(None, name, seconds, result.status.name.lower())
    if not is_valid(problem, result.plan):
        return PlanOutcome(None, name, seconds, "invalid_plan")
    return PlanOutcome(steps_of(result.plan), name, seconds, "solved")


def is_valid(problem: Problem, plan: SequentialPlan) -> bool:
    import pelea_py.world  # noqa: F401  (first: it defers an import of UP's)
    from unified_planning.engines import ValidationResultStatus

    with problem.environment.factory.PlanValidator(problem_kind=problem.kind, plan_kind=plan.kind) as validator:
        return validator.validate(problem, plan).status is ValidationResultStatus.VALID


def plan_from_steps(problem: Problem, steps: tuple[PlanStep, ...]) -> SequentialPlan:
    """A UP plan for ``problem`` from named steps, e.g. to check a plan against another domain."""
    from unified_planning.plans import ActionInstance, SequentialPlan

    instances = [
        ActionInstance(problem.action(name), tuple(problem.object(a) for a in args)) for name, args in steps
    ]
    return SequentialPlan(instances)
