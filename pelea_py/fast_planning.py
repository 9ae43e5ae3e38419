"""The warm planning path: answers in milliseconds, always with a plan valid for the state.

Through ``OneshotPlanner`` a replan costs a planner process start-up and a
fresh translation each time (~0.2 s for Fast Downward, ~0.4 s for ENHSP). Two
real-planner techniques avoid that, and neither is a planner of its own:

* :class:`PlanLibrary` keeps plans the real planners produced, keyed by the
  exact state they start from: every suffix of every plan, and recovery plans
  computed ahead for each exogenous event the use case defines, from every
  state the current plan passes through. A hit is simulated from the actual
  state with unified-planning's simulator before it is used.
* :class:`WarmFastDownward` translates the task once, in-process, with Fast
  Downward's own translator, and per replan only writes the new initial state
  into the translated task and runs Fast Downward's search binary on it.

When neither can serve — a state the translated task cannot express, a
numeric task, a search that finds nothing — the caller falls back to the plain
``OneshotPlanner`` call.
"""

from __future__ import annotations

import contextlib
import io
import re
import subprocess
import tempfile
import threading
import time
from collections import deque
from importlib import resources
from pathlib import Path

from pelea_py.planning import PlanStep
from pelea_py.state import GroundAtom, StateKey, WorldState, state_key
from pelea_py.world import Task


class PlanLibrary:
    """Plans by the state they start from; a lookup returns only a plan that checks out.

    "Checks out" means simulated with unified-planning from exactly the state it is
    keyed by (the key is the whole state). Plans this process stored were simulated
    as they were stored; those computed ahead elsewhere are simulated here while
    decision support is idle (:meth:`check_ahead`), or at lookup if that has not
    happened yet — so a hit costs a dictionary lookup when the patient walks away.
    """

    def __init__(self, task: Task) -> None:
        self.task = task
        self._plans: dict[StateKey, tuple[PlanStep, ...]] = {}
        self._checked: dict[StateKey, tuple[PlanStep, ...]] = {}  # the exact plan simulated from the key
        self._to_check: deque[StateKey] = deque()
        self._lock = threading.Lock()

    def __len__(self) -> int:
        return len(self._plans)

    def add_with_suffixes(self, state: WorldState, steps: tuple[PlanStep, ...]) -> None:
        """Store the plan for ``state`` and each remaining suffix for the states it passes through."""
        entries = suffix_entries(self.task, state, steps)  # simulates every entry from its own state
        with self._lock:
            for entry_state, entry_steps in entries:
                key = state_key(entry_state)
                if self._plans.setdefault(key, entry_steps) == entry_steps:
                    self._checked[key] = entry_steps

    def add_entries(self, entries: list[tuple[WorldState, tuple[PlanStep, ...]]]) -> None:
        """Store plans computed elsewhere; the first one (where a recovery starts) is checked ahead."""
        with self._lock:
            for state, steps in entries:
                self._plans.setdefault(state_key(state), steps)
            if entries:
                self._to_check.append(state_key(entries[0][0]))

    def clear(self) -> None:
        with self._lock:
            self._plans.clear()
            self._checked.clear()
            self._to_check.clear()

    def lookup(self, state: WorldState) -> tuple[PlanStep, ...] | None:
        key = state_key(state)
        with self._lock:
            candidate = self._plans.get(key)
            checked = candidate is not None and self._checked.get(key) == candidate
        if candidate is None or checked or self._check(key, candidate):
            return candidate
        return None

    def check_ahead(self, budget: float) -> int:
        """Simulate stored plans not checked yet, for about ``budget`` seconds; returns how many.

        Call it from the thread that plans: unified-planning's objects are not thread-safe.
        """
        done, until = 0, time.perf_counter() + budget
        while time.perf_counter() < until:
            with self._lock:
                if not self._to_check:
                    break
                key = self._to_check.popleft()
                candidate = self._plans.get(key)
            if candidate is not None and self._checked.get(key) != candidate:
                self._check(key, candidate)
                done += 1
        return done

    def _check(self, key: StateKey, steps: tuple[PlanStep, ...]) -> bool:
        facts, values = key
        if self.task.reaches_goals(WorldState(facts, dict(values)), steps):
            with self._lock:
                self._checked[key] = steps
            return True
        with self._lock:
            if self._plans.get(key) == steps:
                del self._plans[key]  # it will never fit: let a real planner's answer take its place
        return False


def suffix_entries(task: Task, state: WorldState, steps: tuple[PlanStep, ...]) -> list[tuple[WorldState, tuple[PlanStep, ...]]]:
    """``(state, plan)`` and ``(state after k steps, the rest)`` for every k; empty if it is no plan."""
    entries = []
    for index in range(len(steps) + 1):
        entries.append((state, tuple(steps[index:])))
        if index < len(steps):
            state = task.apply(state, *steps[index])
            if state is None:
                return []
    return entries


def _downward_binary() -> Path:
    return Path(str(resources.files("up_fast_downward") / "downward" / "builds" / "release" / "bin" / "downward"))


#: Fast Downward's "lama-first" configuration, the one UP's fast-downward engine runs.
LAMA_FIRST = (
    "let(hlm, eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),"
    "cost_type=one),let(hff, eval_modify_costs(ff(),cost_type=one),"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"
)

_ATOM = re.compile(r"^(Negated)?Atom ([^(]+)\((.*)\)$")
_STEP = re.compile(r"^\((.*)\)$")


def _atom_of(value_name: str) -> tuple[bool, GroundAtom] | None:
    match = _ATOM.match(value_name)
    if match is None:
        return None
    args = tuple(a.strip() for a in match.group(3).split(",") if a.strip())
    return match.group(1) is None, (match.group(2), *args)


class WarmFastDownward:
    """Fast Downward with the translation done once per session and only the search per replan."""

    def __init__(self, domain: str | Path, problem: str | Path, initial: WorldState, search_timeout: float = 30.0) -> None:
        from fast_downward.translate import normalize, options, pddl_parser
        from fast_downward.translate.main import pddl_to_sas

        self.search_timeout = search_timeout
        with contextlib.redirect_stdout(io.StringIO()):
            options.set_options([str(domain), str(problem)])
            task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
            normalize.normalize(task)
            self.sas = pddl_to_sas(task)
        self.binary = _downward_binary()
        self.values: list[dict[GroundAtom, int]] = []  # per variable: atom -> value meaning "it holds"
        self.defaults: list[int] = []  # per variable: the value when none of its atoms holds
        represented: set[GroundAtom] = set()
        for names in self.sas.variables.value_names:
            holds, default = {}, None
            for value, name in enumerate(names):
                parsed = _atom_of(name)
                if parsed is None or not parsed[0]:
                    default = value
                else:
                    holds[parsed[1]] = value
            represented |= set(holds)
            self.values.append(holds)
            self.defaults.append(default)
        self.represented = frozenset(represented)
        rendered = io.StringIO()
        self.sas.output(rendered)
        head, rest = rendered.getvalue().split("begin_state\n", 1)
        self._text_before_init, self._text_after_init = head + "begin_state\n", "end_state\n" + rest.split("end_state\n", 1)[1]
        # Atoms the translator folded away as constants: true initially and never changed.
        self.fixed = frozenset(a for a in initial.facts if a not in self.represented)

    def initial_values(self, state: WorldState) -> list[int] | None:
        """The translated task's initial state for ``state``, or None if it cannot express it."""
        outside = frozenset(a for a in state.facts if a not in self.represented)
        if outside != self.fixed:
            return None  # a fact the translation took as constant (or unreachable) changed
        values = []
        for holds, default in zip(self.values, self.defaults):
            true = [v for atom, v in holds.items() if atom in state.facts]
            if len(true) > 1 or (not true and default is None):
                return None  # the state breaks an invariant the translator relied on
            values.append(true[0] if true else default)
        return values

    def plan(self, state: WorldState) -> tuple[PlanStep, ...] | None:
        values = self.initial_values(state)
        if values is None:
            return None
        text = self._text_before_init + "".join(f"{v}\n" for v in values) + self._text_after_init
        with tempfile.TemporaryDirectory(prefix="pelea-fd-") as folder:
            plan_file = Path(folder) / "plan"
            try:
                subprocess.run(
                    [str(self.binary), "--search", LAMA_FIRST, "--internal-plan-file", str(plan_file)],
                    input=text, capture_output=True, text=True, timeout=self.search_timeout, cwd=folder,
                )
            except subprocess.TimeoutExpired:
                return None
            if not plan_file.is_file():
                return None
            return _read_plan(plan_file.read_text())


def _read_plan(text: str) -> tuple[PlanStep, ...]:
    steps = []
    for line in text.splitlines():
        match = _STEP.match(line.strip())
        if match:
            name, *args = match.group(1).split()
            steps.append((name, tuple(args)))
    return tuple(steps)
