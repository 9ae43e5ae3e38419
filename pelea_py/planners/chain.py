"""The chain of planners decision support plans with: each asked in turn until one answers.

``decision_support.planner`` names the chain (``auto``: Kairos in-process; or a
list such as ``kairos,enhsp-opt``), and the default engine for the task's kind
(ENHSP for numeric tasks, Fast Downward for classical ones) always closes it, so
that a planner that crashes, times out, declines the task or returns an invalid
plan does not end the session while another can still answer. Only a planner's
proof that no plan exists ends the chain early. The outcome says which planner
served and, when one before it failed, why.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from pelea_py.core.state import WorldState
from pelea_py.errors import describe_error
from pelea_py.planners.kairos import IN_PROCESS, KairosPlanner
from pelea_py.planners.up_engines import CLASSICAL_ENGINE, NUMERIC_ENGINE, engine_for
from pelea_py.ports.planner import PLANNERS, Planner, PlanningTask, PlanOutcome

if TYPE_CHECKING:
    from pelea_py.core.task import Task


class PlannerChain:
    """Plans for states: Kairos in-process first when asked for, the other planners behind it.

    A planner itself (:class:`pelea_py.ports.planner.Planner`): decision support asks it alone."""

    name = "chain"

    def __init__(self, domain: str | Path, problem: str | Path, engine: str | None = None,
                 timeout: float | None = None) -> None:
        self.domain, self.problem = Path(domain), Path(problem)
        self.engine = engine
        self.timeout = timeout
        self._task: Task | None = None
        self.planning_task = PlanningTask(self.domain, self.problem, timeout, lambda: self.task)
        self.in_process: KairosPlanner | None = None
        if IN_PROCESS in self.asked():
            self.in_process = PLANNERS.create(IN_PROCESS, self.planning_task)  # type: ignore[assignment]
        self._others: dict[str, Planner | None] = {}

    @property
    def task(self) -> Task:
        """The task in unified-planning, loaded when first needed: only the planners behind Kairos
        plan with it, and importing unified-planning is most of a node's start-up."""
        if self._task is None:
            from pelea_py.core.pddl_input import load_task

            self._task = load_task(self.domain, self.problem)
        return self._task

    def plan(self, state: WorldState) -> PlanOutcome:
        """The first plan a planner of the chain finds (or proves there is none), timed from the start."""
        started = time.perf_counter()
        failures: list[str] = []
        for planner in self.planners():
            try:
                outcome = planner.plan(state)
            except Exception as error:
                failures.append(f"{planner.name} failed: {describe_error(error)}")
                continue
            if outcome.solved or outcome.status == "unsolvable_proven":
                note = "; ".join(failures)
                status = f"{outcome.status} (after {note})" if note else outcome.status
                return replace(outcome, seconds=time.perf_counter() - started, status=status)
            failures.append(f"{planner.name}: {outcome.status}")
        return PlanOutcome(None, "none", time.perf_counter() - started, "; ".join(failures) or "no engine")

    def planners(self) -> Iterator[Planner]:
        """The planners to ask, in order: Kairos first when it is in the chain and could read the
        task; then the others, each made when first reached."""
        if self.in_process is not None:
            yield self.in_process
        for name in self.engine_chain():
            if name == IN_PROCESS:
                continue
            if name not in self._others:
                self._others[name] = PLANNERS.create(name, self.planning_task)
            planner = self._others[name]
            if planner is not None:
                yield planner

    def release(self) -> None:
        """Free what the last plan left behind; decision support calls it once its answer is out."""
        if self.in_process is not None:
            self.in_process.release()
        for planner in self._others.values():
            if planner is not None:
                planner.release()

    def asked(self) -> list[str]:
        """The planners asked for, in order (``auto``: Kairos in-process)."""
        asked = [e.strip() for e in (self.engine or "auto").split(",") if e.strip()]
        return [IN_PROCESS if e == "auto" else e for e in asked]

    def engine_chain(self) -> list[str]:
        """The planners to try, in order: those asked for, then the unified-planning default for the
        problem's kind (told by Kairos when it read the domain, so unified-planning need not load)."""
        asked = self.asked()
        if self.in_process is not None:
            default = NUMERIC_ENGINE if self.in_process.numeric else CLASSICAL_ENGINE
        else:
            default = engine_for(self.task.problem)
        return asked + ([default] if default not in asked else [])
