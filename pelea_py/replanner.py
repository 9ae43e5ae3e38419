"""Decision support's planning policy: the warm path first, the plain planner call behind it.

Order for each request: a plan from the :class:`~pelea_py.fast_planning.PlanLibrary`
(checked against the state), then warm Fast Downward (classical tasks), then
the plain ``OneshotPlanner`` call. Every plan that comes out has been simulated
from the requested state to the goals. Each new plan is stored with its
suffixes, and a helper process plans ahead the recovery from each exogenous
event at each state the plan passes through — the paper's "less than 0.01 s"
needs the answer ready before the patient walks away. The helper is a process
(not a thread) because unified-planning's objects are not safe to share
between threads; it uses the machine's second core.
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
import threading
import time
from pathlib import Path

from pelea_py.fast_planning import (
    PlanLibrary,
    WarmFastDownward,
    state_key,
    suffix_entries,
)
from pelea_py.pddl_input import load_task
from pelea_py.planning import CLASSICAL_ENGINE, PlanOutcome, PlanStep, engine_for, solve
from pelea_py.state import WorldState
from pelea_py.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.world import Task

LIBRARY_ENGINE = "plan-library"
WARM_ENGINE = "fast-downward-warm"
_DONE = "done"


class Replanner:
    """Plans for states; fast when it can be, always valid, and able to say which path served."""

    def __init__(
        self,
        domain: str | Path,
        problem: str | Path,
        info: UseCaseInfo,
        engine: str | None = None,
        timeout: float | None = None,
        warm: bool = True,
        anticipate: bool = True,
    ) -> None:
        self.domain, self.problem = Path(domain), Path(problem)
        self.info = info
        self.task = load_task(domain, problem)
        self.engine = engine
        self.timeout = timeout
        self.warm = warm
        self.library = PlanLibrary(self.task)
        self.warm_fd = self._warm_fast_downward() if warm else None
        self._pending = 0
        self._unstored: list[tuple[WorldState, tuple[PlanStep, ...]]] = []
        self._pending_lock = threading.Lock()
        self._helper = None
        if warm and anticipate and info.events:
            self._start_helper()

    def _warm_fast_downward(self) -> WarmFastDownward | None:
        if self.engine_chain()[0] != CLASSICAL_ENGINE:
            return None
        try:
            return WarmFastDownward(self.domain, self.problem, self.task.initial_state())
        except Exception:  # a task the translator refuses: the plain path still serves
            return None

    def plan(self, state: WorldState) -> PlanOutcome:
        started = time.perf_counter()
        if self.warm:
            steps = self.library.lookup(state)
            if steps is not None:
                return PlanOutcome(steps, LIBRARY_ENGINE, time.perf_counter() - started, "solved")
            if self.warm_fd is not None:
                steps = self.warm_fd.plan(state)
                if steps is not None and self.task.reaches_goals(state, steps):
                    self.remember(state, steps)
                    return PlanOutcome(steps, WARM_ENGINE, time.perf_counter() - started, "solved")
        outcome = self.plan_with_engines(state)
        if outcome.steps is not None and self.warm:
            self.remember(state, outcome.steps)
        return outcome

    def plan_with_engines(self, state: WorldState) -> PlanOutcome:
        """The plain call, engine after engine: a planner that crashes, times out or returns an
        invalid plan does not end the session while another engine can still answer."""
        problem = self.task.problem_from(state)
        failures: list[str] = []
        started = time.perf_counter()
        for engine in self.engine_chain():
            try:
                outcome = solve(problem, engine=engine, timeout=self.timeout)
            except Exception as error:
                failures.append(f"{engine} failed: {' '.join(str(error).split())[:200]}")
                continue
            if outcome.steps is not None or outcome.status == "unsolvable_proven":
                note = "; ".join(failures)
                status = f"{outcome.status} (after {note})" if note else outcome.status
                return PlanOutcome(outcome.steps, outcome.engine, time.perf_counter() - started, status)
            failures.append(f"{engine}: {outcome.status}")
        return PlanOutcome(None, "none", time.perf_counter() - started, "; ".join(failures) or "no engine")

    def engine_chain(self) -> list[str]:
        """The engines to try, in order: those asked for, then the default for the problem's kind."""
        asked = [e.strip() for e in (self.engine or "").split(",") if e.strip()]
        default = engine_for(self.task.problem)
        return asked + ([default] if default not in asked else [])

    def check_ahead(self, budget: float = 0.005) -> int:
        """Use idle time to simulate the recoveries planned ahead, so a hit is served at once."""
        return self.library.check_ahead(budget) if self.warm else 0

    def remember(self, state: WorldState, steps: tuple[PlanStep, ...]) -> None:
        """Note a new plan; it is stored by :meth:`flush`, once the answer is out."""
        self._unstored.append((state, steps))

    def flush(self) -> None:
        """Store the plans given since the last call, and have the recoveries along them planned ahead."""
        while self._unstored:
            state, steps = self._unstored.pop(0)
            self.library.add_with_suffixes(state, steps)
            if self._helper is not None:
                with self._pending_lock:
                    self._pending += 1
                self._jobs.put((state, steps))

    # -- planning ahead, in a helper process -----------------------------------------------
    def _start_helper(self) -> None:
        context = multiprocessing.get_context("spawn")
        self._jobs = context.Queue()
        self._results = context.Queue()
        self._helper = context.Process(
            target=_plan_ahead,
            args=(str(self.domain), str(self.problem), self.info, self.engine_chain(), self.timeout, self._jobs,
                  self._results),
            name="pelea-plan-ahead",
            daemon=True,
        )
        self._helper.start()
        threading.Thread(target=self._collect, name="plan-ahead-results", daemon=True).start()

    def _collect(self) -> None:
        while True:
            message = self._results.get()
            if message == _DONE:
                with self._pending_lock:
                    self._pending -= 1
            else:
                self.library.add_entries(message)

    def wait_until_anticipated(self, timeout: float = 300.0) -> bool:
        """For benchmarks and tests: block until planning ahead (and checking ahead) has caught up,
        as decision support's idle time would."""
        self.flush()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self._pending_lock:
                if self._pending == 0:
                    self.check_ahead(max(0.0, deadline - time.monotonic()))
                    return True
            time.sleep(0.05)
        return False

    def close(self) -> None:
        if self._helper is not None and self._helper.is_alive():
            self._helper.terminate()
            self._helper.join(timeout=2)


def event_bindings(task: Task, info: UseCaseInfo) -> list[tuple[str, list[str]]]:
    """Every way each event can happen in this problem: one argument per parameter, of its type."""
    bindings = []
    for name, spec in info.events.items():
        choices = []
        for _, type_name in spec.params:
            objects = task.problem.objects(task.problem.user_type(type_name)) if type_name else task.problem.all_objects
            choices.append([o.name for o in objects])
        bindings += [(name, list(args)) for args in itertools.product(*choices)]
    return bindings


def _plan_ahead(domain, problem, info: UseCaseInfo, engines: list[str], timeout, jobs, results) -> None:
    """Helper process: for each plan, the recovery from every event at every state along it."""
    from pelea_py.launcher import die_with_parent

    die_with_parent()
    os.nice(10)  # planning ahead must never take the CPU from the nodes reacting now (nor its planners)
    task = load_task(domain, problem)
    bindings = event_bindings(task, info)
    planned: set = set()
    while True:
        state, steps = jobs.get()
        try:
            for prefix in (s for s, _ in suffix_entries(task, state, steps)):
                for event, args in bindings:
                    interrupted = interrupt_nominal_flow(info.apply_event(prefix, event, args))
                    if state_key(interrupted) in planned:
                        continue
                    planned.add(state_key(interrupted))
                    steps = _first_plan(task.problem_from(interrupted), engines, timeout)
                    if steps is not None:
                        results.put(suffix_entries(task, interrupted, steps))
        finally:
            results.put(_DONE)


def _first_plan(problem, engines: list[str], timeout) -> tuple[PlanStep, ...] | None:
    for engine in engines:
        try:
            outcome = solve(problem, engine=engine, timeout=timeout)
        except Exception:
            continue  # planning ahead is an optimisation: a failure here changes nothing
        if outcome.steps is not None:
            return outcome.steps
    return None
