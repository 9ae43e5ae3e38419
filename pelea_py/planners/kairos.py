"""Kairos in-process: every request planned cold in decision support's own process, every plan validated.

Kairos (``kairos-planner``, a compiled numeric and temporal PDDL planner with a
Python API) plans in decision support's own process: the domain is parsed once
per session, and per request only the problem's initial state is written anew
from the requested state. Its plan is checked by Kairos' validator against the
domain and that state (parsed again for it) before it is published: a few
milliseconds where a planner started through unified-planning takes a large part
of a second (docs/performance.md has the figures).

Four details decide the speed: the search runs in Kairos' own thread and each
plan is taken the moment it is found (``Search.next_plan``), where
``Planner.solve()`` and ``stop_after_no_improvement`` end only on Kairos' own
ticks; the search goes on for better plans for a share of the time the first one
took (:data:`IMPROVEMENT_SHARE`), so the robot is not sent round a needless detour
and a task is not held for a fixed time, and each plan is validated while the
search goes on; a finished search is destroyed once the answer is out
(:meth:`KairosPlanner.release`: Kairos frees its state space then, which takes
time on large tasks); and nothing but the ``(:init …)`` block is rewritten per request.

Whatever Kairos declines — a domain it cannot read, a search that ends without a
plan — goes to the next planner of the chain (:mod:`pelea_py.planners.chain`):
unified-planning's engines, whose plans UP's validator checks. Only an
unsolvability Kairos has proven by exhausting the search ends the chain.
"""

from __future__ import annotations

import re
import time
from fractions import Fraction
from pathlib import Path

import kairos

from pelea_py.core.payloads import Step
from pelea_py.core.state import WorldState
from pelea_py.errors import describe_error
from pelea_py.ports.planner import PlanningTask, PlanOutcome

IN_PROCESS = "kairos"
#: After a plan, the search goes on for a better one for this share of the time the first plan
#: took (at least IMPROVEMENT_FLOOR seconds; the plan's validation counts toward it, and the wait is
#: rounded to Kairos' whole milliseconds), the window opening again with each better plan. A
#: first plan can carry a stray step (a greeting again after the exercise was restored), which
#: the next plans of the search remove (the rehabilitation's recoveries are proven optimal soon
#: after the first plan: docs/performance.md). A share, not a fixed time: a bigger task, or a
#: busy machine, gets a window in proportion.
IMPROVEMENT_SHARE = 0.25
IMPROVEMENT_FLOOR = 0.001
#: The search's own limit when decision support sets none (Kairos' default).
SEARCH_LIMIT = 30.0


class KairosPlanner:
    """Kairos through its own API, for one domain and problem; ``plan`` takes only a state."""

    name = IN_PROCESS

    def __init__(self, domain_text: str, problem_text: str, timeout: float | None = None) -> None:
        self.timeout = timeout
        self.domain = kairos.parse_domain(domain_text, "domain.pddl")
        self.checking_domain = kairos.parse_domain(domain_text, "domain.pddl")  # the validator's (see valid)
        self.head, self.tail = _around_init(problem_text)
        kairos.parse_problem(problem_text, self.domain, "problem.pddl")  # refuses now, not at the first request
        kairos.parse_problem(self.problem_text(WorldState(frozenset(), {})), self.domain, "problem.pddl")  # a good split
        self.last_status = ""
        self.last_reason = ""  # Kairos' words on why it found no plan
        self.finished: list[kairos.Search] = []  # stopped, destroyed by release()

    @classmethod
    def for_task(cls, name: str, task: PlanningTask) -> KairosPlanner | None:
        """The planner (the registry's factory), or None if Kairos cannot read the pair (the rest of
        the chain then serves)."""
        return cls.for_files(task.domain, task.problem, task.timeout)

    @classmethod
    def for_files(cls, domain: Path, problem: Path, timeout: float | None = None) -> KairosPlanner | None:
        """The planner, or None if Kairos cannot read the pair."""
        problem_text = problem.read_text(encoding="utf-8", errors="replace")
        try:
            return cls(domain.read_text(encoding="utf-8", errors="replace"), problem_text, timeout)
        except (kairos.PddlError, ValueError, RuntimeError):
            pass
        # A known quirk of published domains; read with the pddl parser, imported only for it.
        from pelea_py.core.pddl_input import distinct_declaration_parameters

        repaired = distinct_declaration_parameters(domain)
        try:
            return None if repaired is None else cls(repaired, problem_text, timeout)
        except (kairos.PddlError, ValueError, RuntimeError):
            return None

    @property
    def numeric(self) -> bool:
        return "numeric-fluents" in self.domain.features()

    def problem_text(self, state: WorldState) -> str:
        return f"{self.head}(:init {init_text(state)})\n{self.tail}"

    def plan(self, state: WorldState) -> PlanOutcome:
        """A validated plan from ``state``, or why there is none: proven unsolvable (with Kairos'
        reason), out of time, or Kairos failing on the task."""
        started = time.perf_counter()
        try:
            steps = self.search(state, self.timeout)
        except (kairos.PddlError, RuntimeError, ValueError) as error:
            steps, self.last_status = None, f"failed: {describe_error(error)}"
        seconds = time.perf_counter() - started
        if steps is not None:
            return PlanOutcome(steps, IN_PROCESS, seconds, "solved")
        why = self.last_reason if self.last_status == "unsolvable_proven" else ""
        return PlanOutcome(None, IN_PROCESS, seconds, self.last_status, why)

    def search(self, state: WorldState, timeout: float | None) -> tuple[Step, ...] | None:
        """A validated plan from ``state``; None when Kairos has none (see ``last_status``)."""
        self.release()
        text = self.problem_text(state)
        problem = kairos.parse_problem(text, self.domain, "problem.pddl")
        limit = SEARCH_LIMIT if timeout is None else timeout
        started = time.monotonic()
        search = kairos.Planner().start(problem, anytime=True, timeout=limit)
        self.finished.append(search)
        try:
            plan = search.next_plan(limit)  # the first plan, the moment it is found (None: none, or out of time)
            if plan is None:
                search.stop()  # out of time by our clock, though Kairos' may not have ended it yet
                result = search.wait()
                if result.plan is None:
                    self.last_status, self.last_reason = _why_no_plan(result), _diagnosis(result)
                    return None
                plan, valid = result.plan, self.valid(text, result.plan)  # the search is over: no better one
            else:
                window = max(IMPROVEMENT_FLOOR, IMPROVEMENT_SHARE * (time.monotonic() - started))
                plan, valid = self._improved(search, text, plan, window)
        finally:
            search.stop()
        if not valid:
            self.last_status = "invalid_plan"
            return None
        # Kairos, like unified-planning, spells every name in lower case: the steps match the task's.
        return tuple(Step(s.name, list(s.args)) for s in plan.steps)

    def _improved(self, search: kairos.Search, text: str, plan: kairos.Plan, window: float) -> tuple[kairos.Plan, bool]:
        """The last of the plans that come within ``window`` of each other, and whether it is valid;
        each plan is validated while the search looks for a better one."""
        while True:
            found = time.monotonic()
            valid = self.valid(text, plan)
            better = search.next_plan(_whole_ms(found + window - time.monotonic()))
            if better is None:  # none in time, or the plan is proven optimal
                return plan, valid
            plan = better

    def valid(self, problem_text: str, plan: kairos.Plan) -> bool:
        """Kairos' validator on the plan, against the problem parsed again with a domain of its own:
        it runs while the search goes on, and shares nothing with it."""
        return kairos.validate(kairos.parse_problem(problem_text, self.checking_domain, "problem.pddl"), plan).valid

    def release(self) -> None:
        """Destroy the searches done: Kairos frees their state space now (after the answer is out)."""
        self.finished.clear()


def unreachable_goal(domain_text: str, problem_text: str, timeout: float) -> str | None:
    """Why the problem's goal can never be reached, when Kairos proves it within ``timeout`` seconds;
    None when it finds a plan, runs out of time or cannot read the task (nothing is proven then)."""
    return first_plan(domain_text, problem_text, timeout)[1]


def first_plan(domain_text: str, problem_text: str, timeout: float) -> tuple[tuple[Step, ...] | None, str | None]:
    """Kairos' first plan for the problem within ``timeout`` seconds, or why its goal can never be
    reached when Kairos proves it; (None, None) when it runs out of time or cannot read the task."""
    try:
        domain = kairos.parse_domain(domain_text, "domain.pddl")
        result = kairos.Planner().solve(kairos.parse_problem(problem_text, domain, "problem.pddl"), anytime=False,
                                        timeout=timeout)
    except (kairos.PddlError, ValueError, RuntimeError):
        return None, None
    if result.plan is not None:
        return tuple(Step(s.name, list(s.args)) for s in result.plan.steps), None
    if _why_no_plan(result) != "unsolvable_proven":
        return None, None
    return None, _diagnosis(result) or "the planner proved it"


def _whole_ms(seconds: float) -> float:
    """``seconds`` to the nearest whole millisecond: ``Search.next_plan`` waits whole milliseconds
    only (asked less than one, it waits none at all)."""
    return max(0, round(seconds * 1000)) / 1000


def _why_no_plan(result: kairos.SolveResult) -> str:
    """A search that ended without a plan: a proof (the search exhausted), its time used, or else."""
    if result.status is kairos.Status.UNSOLVABLE and result.stop_reason is kairos.StopReason.EXHAUSTED:
        return "unsolvable_proven"
    if result.stop_reason is kairos.StopReason.TIMEOUT:
        return "timeout"
    return result.status.name.lower()


def _diagnosis(result: kairos.SolveResult) -> str:
    """Kairos' own account of a search without a plan, on one line: the first goal that can never be
    reached and why, along its first reason at each depth (a deeper line follows a colon, a line as
    deep as the last a semicolon), then the other goals named only; or how many states it searched.

    Kairos explains every goal by every action that could add it, nested: 1,500 characters for a
    therapist's first-day slip, mostly the restorer's and corrective actions' branches (they need an
    event that has not happened). Kairos lists the adders in the domain's order, in which a compiled
    use case writes its nominal flow first: the first branch alone is followed, and a circle (a need
    met only by what needs it) is said as one. The other goals are named, not explained."""
    said: list[str] = []
    for diagnostic in result.diagnostics:
        lines = [line for line in diagnostic.message.splitlines() if line.strip()]
        if lines and not lines[0].startswith(" ") and len(lines) > 1 and lines[1].lstrip() == lines[1]:
            heading = _words(lines[0])  # over the goals' own lines, each of which says it again
            said.append("" if heading == "the goal needs atoms that no action can reach" else heading)
            lines = lines[1:]
        said.append(_first_reasons(lines))
    return ": ".join(part for part in said if part)


def _first_reasons(lines: list[str]) -> str:
    """The first top-level item with its first branch all the way down; the other top-level items named."""
    if not lines:
        return ""
    depth = last = _indent(lines[0])
    chain, needed, others, following = [_words(lines[0])], [], [], True
    for line in lines[1:]:
        indent = _indent(line)
        if indent == depth:
            others.append(_words(line).removesuffix(" can never be reached"))
        elif following and indent > last:
            chain.append(_words(line))
            last = indent
            need = re.search(r"needs (\(.*?\))", chain[-1])
            if need and need.group(1) in needed:
                chain[-1] += " (a circle: each needs the other first)"
                following = False
            needed += [need.group(1)] if need else []
        else:
            following = False  # the first branch has ended: its siblings are other ways, not reasons
    text = ": ".join(chain)
    return text + (f"; nor can {', '.join(others)}" if others else "")


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def _words(line: str) -> str:
    """One of Kairos' lines, without its typing of variables (``?r - robot`` is ``?r``) and its jargon."""
    words = " ".join(line.split()).rstrip(":.").removeprefix("no plan: ")
    words = re.sub(r"(\?[\w-]+) - [\w-]+", r"\1", words)
    return _searched_all(words)


_EXHAUSTED = re.compile(r"every state reachable from the initial one was searched \((\d+) states?\) and none "
                        r"satisfies the goal")


def _searched_all(words: str) -> str:
    """Kairos' "every state reachable … (N states)" in a model's words: its states are the search's
    situations, not the boxes a use case draws, and its count is of what is left after its own
    reductions ("1" where an action applies at the start): said without it."""
    if _EXHAUSTED.fullmatch(words) is None:
        return words
    return "the planner searched every situation reachable from the start, and none satisfies the goal"


_INIT = re.compile(r"\(\s*:init\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")


def _around_init(text: str) -> tuple[str, str]:
    """The problem text before and after its ``(:init …)`` block (comments skipped)."""
    match = _INIT.search(_COMMENT.sub(lambda m: " " * len(m.group()), text))  # same offsets, no comments
    if match is None:
        raise ValueError("the problem has no (:init ...) section")
    depth, index = 0, match.start()
    while index < len(text):
        char = text[index]
        if char == ";":
            index = text.find("\n", index)
            if index < 0:
                break
            continue
        depth += (char == "(") - (char == ")")
        index += 1
        if depth == 0:
            return text[: match.start()], text[index:]
    raise ValueError("the problem's (:init ...) section is not closed")


def _number(value) -> str:
    value = Fraction(value).limit_denominator(10**9) if not isinstance(value, Fraction) else value
    return str(value.numerator) if value.denominator == 1 else repr(float(value))


def init_text(state: WorldState) -> str:
    """The state as a PDDL ``:init`` body: its facts and every numeric value."""
    facts = [f"({' '.join(atom)})" for atom in sorted(state.facts)]
    values = [f"(= ({' '.join(key)}) {_number(value)})" for key, value in sorted(state.values.items())]
    return " ".join(facts + values)
