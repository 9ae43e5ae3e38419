"""unified-planning's engines behind the planner port: engine choice, solving, plan validation.

Decision support and the tests share this module so that a plan the tests
accept is exactly a plan the running system would dispatch. unified-planning is
imported by the functions that use it, not here: decision support plans with
Kairos and loads unified-planning (it is slow to import) only if it has to fall back.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from pelea_py.core.payloads import Step
from pelea_py.core.state import WorldState
from pelea_py.core.task_kind import describe_features
from pelea_py.ports.planner import PlanningTask, PlanOutcome

if TYPE_CHECKING:
    from unified_planning.model import Problem
    from unified_planning.plans import SequentialPlan

CLASSICAL_ENGINE = "fast-downward"
NUMERIC_ENGINE = "enhsp-opt"

class EnginePlanner:
    """One of unified-planning's engines, by its name, planning from a state of the task."""

    def __init__(self, name: str, task: PlanningTask) -> None:
        self.name, self.task = name, task

    def plan(self, state: WorldState) -> PlanOutcome:
        return solve(self.task.load_task().problem_from(state), engine=self.name, timeout=self.task.timeout)

    def release(self) -> None:
        """Nothing is kept between calls."""


def engine_for(problem: Problem) -> str:
    """Fast Downward for classical problems, ENHSP when numeric fluents are involved."""
    kind = problem.kind
    numeric = kind.has_numeric_fluents() or kind.has_int_fluents() or kind.has_real_fluents()
    return NUMERIC_ENGINE if numeric else CLASSICAL_ENGINE


def steps_of(plan: SequentialPlan) -> tuple[Step, ...]:
    return tuple(Step(a.action.name, [str(p.object().name) for p in a.actual_parameters]) for a in plan.actions)


def solve(problem: Problem, engine: str | None = None, timeout: float | None = None) -> PlanOutcome:
    """Plan with ``engine`` (or the one the problem's kind calls for) and validate the plan.

    The engines come from the problem's own UP environment, so a background
    thread with its own environment can plan beside the main one.
    """
    from unified_planning.engines import PlanGenerationResultStatus

    import pelea_py.core.task  # noqa: F401  (first: it defers an import of UP's and silences its credits banner)

    name = engine or engine_for(problem)
    started = time.perf_counter()
    refusal = declines(problem, name)
    if refusal is not None:  # UP would only warn, then fail without a word (or plan for another task)
        return PlanOutcome(None, name, time.perf_counter() - started, refusal)
    given, map_back = _as_engine_reads_it(problem, name)
    with problem.environment.factory.OneshotPlanner(name=name) as planner:
        result = planner.solve(given, timeout=timeout)
    seconds = time.perf_counter() - started
    solved = (PlanGenerationResultStatus.SOLVED_SATISFICING, PlanGenerationResultStatus.SOLVED_OPTIMALLY)
    if result.status not in solved or result.plan is None:
        return PlanOutcome(None, name, seconds, result.status.name.lower())
    plan = result.plan if map_back is None else result.plan.replace_action_instances(map_back)
    if not is_valid(problem, plan):
        return PlanOutcome(None, name, seconds, "invalid_plan")
    return PlanOutcome(steps_of(plan), name, seconds, "solved")


def _as_engine_reads_it(problem: Problem, engine: str) -> tuple[Problem, Callable | None]:
    """The problem as ``engine`` plans it right, and how to map its plan back (None: as it is).

    ENHSP reads a quantified effect on a number — ``(forall (?p - person) (assign (waves ?p) 0))``,
    the restorer of an island whose loop counts per object — wrongly: it proved such tasks unsolvable.
    With the quantifiers expanded over the objects first (unified-planning's own compiler), it plans them.
    Before that, every engine is given the task without its actions that change nothing (see
    :func:`_without_idle_actions`): no plan needs one, and Fast Downward cannot read them as UP writes them.
    """
    problem = _without_idle_actions(problem)
    if not engine.startswith("enhsp") or "FORALL_EFFECTS" not in problem.kind.features:
        return problem, None
    from unified_planning.engines import CompilationKind

    kind = CompilationKind.QUANTIFIERS_REMOVING
    with problem.environment.factory.Compiler(problem_kind=problem.kind, compilation_kind=kind) as compiler:
        compiled = compiler.compile(problem, kind)
    return compiled.problem, compiled.map_back_action_instance


def _without_idle_actions(problem: Problem) -> Problem:
    """``problem`` less its actions without effects (a workflow's step back to a state whose facts
    already hold). unified-planning writes such an action with no ``:effect`` at all, which Fast
    Downward's translator refuses ("Missing fields"): the task read as an internal error, no plan. Such
    an action leaves every state as it was, so a plan never needs one: the task solves the same
    without it, and its plans are plans of ``problem`` (the other actions are the same objects)."""
    from unified_planning.model import InstantaneousAction

    idle = [a for a in problem.actions if isinstance(a, InstantaneousAction) and not a.effects
            and a.simulated_effect is None]
    if not idle:
        return problem
    given = problem.clone()
    given.clear_actions()
    for action in problem.actions:
        if action not in idle:
            given.add_action(action)
    return given


def declines(problem: Problem, engine: str) -> str | None:
    """Why ``engine`` cannot take ``problem`` (what of the problem it does not support), or None."""
    factory = problem.environment.factory
    if engine not in factory.engines:
        planners = [n for n in factory.engines if "[" not in n and factory.engine(n).is_oneshot_planner()]
        return f"unknown planner (unified-planning's: {', '.join(planners)}; or kairos, in-process)"
    engine_class = factory.engine(engine)
    kind = problem.kind
    if engine_class.supports(kind):
        return None
    missing = set(kind.features) - set(engine_class.supported_kind().features)
    return f"does not support {describe_features(missing) or 'this kind of problem'}"


def is_valid(problem: Problem, plan: SequentialPlan) -> bool:
    from unified_planning.engines import ValidationResultStatus

    import pelea_py.core.task  # noqa: F401  (first: it defers an import of UP's)

    with problem.environment.factory.PlanValidator(problem_kind=problem.kind, plan_kind=plan.kind) as validator:
        return validator.validate(problem, plan).status is ValidationResultStatus.VALID


def plan_from_steps(problem: Problem, steps: Sequence[Step]) -> SequentialPlan:
    """A UP plan for ``problem`` from named steps, e.g. to check a plan against another domain."""
    from unified_planning.plans import ActionInstance, SequentialPlan

    instances = [
        ActionInstance(problem.action(name), tuple(problem.object(a) for a in args)) for name, args in steps
    ]
    return SequentialPlan(instances)
