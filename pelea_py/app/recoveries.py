"""Every event at every step of a problem's plan, recovered in memory and walked along the drawn flow.

A nominal plan can follow the drawing while a recovery leaves it: after a restart of a welcome
phase, the planner may open the session again mid-quiz to greet someone there. ``pelea check``
therefore plays each event of the model, with each binding of its parameters to the problem's
objects, after each step of the plan, asks the in-process planner for the recovery, and walks the
steps done followed by that recovery (:mod:`compiler.drawn_flow`). The first departure found is a
warning, and so is an event after which the planner proves that no recovery exists (a silent dead
end otherwise: the session would end in "no plan" mid-activity), said at the event with the counter
that ran out, if one did, before the planner's reason. The sweep stops at a time budget and then
says nothing more: only what was seen is reported.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterator

from compiler.drawn_flow import leaves_drawn_flow
from compiler.errors import ModelWarning, SourceRef
from compiler.model import Problem, UseCase
from pelea_py.core.counters import ran_out
from pelea_py.core.payloads import Step
from pelea_py.core.usecase import EventSpec, UseCaseInfo, interrupt_nominal_flow

#: How long ``pelea check`` plays events after the steps of one problem's plan.
RECOVERY_SWEEP_SECONDS = 15.0
#: One recovery plan may take this long; a slower one is passed over.
RECOVERY_PLAN_SECONDS = 2.0


def recovery_leaving_flow(model: UseCase, domain: str, problem_text: str, problem: Problem, plan: tuple[Step, ...],
                          info: UseCaseInfo, budget: float = RECOVERY_SWEEP_SECONDS) -> ModelWarning | None:
    """The first recovery (event, binding, step) whose session leaves the drawn flow, within ``budget``."""
    if model.start is None or not info.events or not plan:
        return None
    from pelea_py.core.task import Task  # unified-planning: imported only when there is something to play
    from pelea_py.planners.kairos import KairosPlanner, first_plan

    task = Task.from_texts(domain, problem_text)
    planner = KairosPlanner(domain, problem_text, timeout=RECOVERY_PLAN_SECONDS)  # writes each state's problem
    deadline = time.monotonic() + budget
    states = states_along(task, plan, task.initial_state())
    for (number, state), (event, args) in itertools.product(enumerate(states, 1), _bindings(model, info, problem)):
        if time.monotonic() > deadline:
            return None
        interrupted = interrupt_nominal_flow(info.apply_event(state, event.name, args))
        recovery, why = first_plan(domain, planner.problem_text(interrupted), RECOVERY_PLAN_SECONDS)  # no anytime
        happened = f"after '{' '.join([event.name, *args])}' at step {number} ({_step(plan[number - 1])})"
        if why is not None:
            reason = "; ".join(part for part in (ran_out(interrupted), why) if part)
            return ModelWarning(_event_where(model, event.name),
                                f"problem '{problem.name}': {happened}, no recovery exists: {reason}")
        if recovery is None:
            continue  # out of time: nothing proven
        said = f"{happened}, the plan"
        steps = [(s.name, s.args) for s in (*plan[:number], *recovery)]
        if leaves_drawn_flow(model, steps, problem.name, said) is not None:  # passing over nothing, then facts
            before = [task.initial_state(), *states[: number - 1], interrupted]
            before += states_along(task, recovery, interrupted)[:-1]
            departure = leaves_drawn_flow(model, steps, problem.name, said, [s.facts for s in before])
            if departure is not None:
                return departure
    return None


def states_along(task, plan: tuple[Step, ...], state) -> list:
    """The state after each step of the plan from ``state`` (as far as the steps apply)."""
    states = []
    for step in plan:
        state = task.apply(state, step.name, list(step.args))
        if state is None:
            break
        states.append(state)
    return states


def _bindings(model: UseCase, info: UseCaseInfo, problem: Problem) -> Iterator[tuple[EventSpec, list[str]]]:
    """Each event with each assignment of the problem's objects of the right type to its parameters."""
    for event in info.events.values():
        slots = [[o.name for o in problem.objects if model.is_subtype(o.type, kind)] for _, kind in event.params]
        for args in itertools.product(*slots):
            yield event, list(args)


def _event_where(model: UseCase, name: str) -> SourceRef:
    return next((e.where for e in model.events if e.name == name), model.where)


def _step(step: Step) -> str:
    return " ".join([step.name, *step.args])
