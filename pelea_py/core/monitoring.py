"""Monitoring's decisions without ROS: messages in, messages out.

Monitoring is the session's authority: it authorizes each action (execution
dispatches step ``next_index`` of the plan named in its status), so no action is
dispatched while it is deciding to replan, and every replan has a reason. This
class holds that session — the phase, the plan, the step, the request awaited,
the results already judged — and answers each input (a plan, a result, a sensed
state, the clock) with the messages to publish, in order. The node only wires it
to topics and keeps :meth:`MonitoringDecisions.memory_changes` in its node memory
before every announcement, so a restarted monitoring takes the session up where it
was (:meth:`MonitoringDecisions.resume`, from the whole memory).

Cross-checks (defence in depth behind the messages' seals): a plan is taken only
for the request awaited, a result only for a dispatch monitoring authorized, with
the step it authorized; anything else is refused, with the reason, through
``refuse``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import Any

from pelea_py.core import topics
from pelea_py.core.belief import Belief
from pelea_py.core.codec import MessageError, from_dict, to_plain
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import (
    ActionResult,
    ExpectedState,
    Plan,
    ReplanRequest,
    StateSnapshot,
    Status,
    Step,
    dispatch_id,
    dispatch_parts,
    snapshot_of,
    state_of,
)
from pelea_py.core.state import GroundAtom, WorldState, atom_text

#: Monitoring's memory names the entry of each authorization and of each judged result this, then
#: its dispatch id (and the result's status).
AUTHORIZED, HANDLED = "authorized ", "handled "
_UNSET = object()  # an entry never kept


class Phase(str, Enum):
    """Where the session is; on the wire as its value (``Status.phase``)."""

    STARTING = "starting"
    PLANNING = "planning"
    EXECUTING = "executing"
    FINISHED = "finished"


@dataclass(frozen=True)
class Limits:
    max_replans: int = 20  # replans in a row without progress before giving up
    result_deadline: float = 25.0  # seconds without a result before the action counts as timed out
    reannounce: float = 1.0  # seconds of silence before the status is announced again
    #: An exogenous event sensed while an action is in flight stops it (a ROS 2 robot: its goal is cancelled)
    #: instead of waiting for its result (the simulated robot's steps are short and scripted around them).
    stop_on_event: bool = False


def _names_its_step(result: ActionResult) -> bool:
    """Whether the result's plan and step index are those its dispatch id names."""
    try:
        return dispatch_parts(result.dispatch_id) == (result.plan_id, result.index)
    except MessageError:
        return False


def _facts(snapshot: StateSnapshot | None) -> frozenset[GroundAtom] | None:
    return None if snapshot is None else frozenset(tuple(f) for f in snapshot.facts if f)


class MonitoringDecisions:
    """The session as monitoring runs it; every ``on_*`` returns what to publish, in order."""

    def __init__(self, belief: Belief, limits: Limits = Limits(),
                 refuse: Callable[[str], None] = lambda reason: None, log: Callable[[str], None] = lambda text: None) -> None:
        self.belief = belief
        self.limits = limits
        self.refuse, self.log = refuse, log
        self.phase = Phase.STARTING
        self.status: Status | None = None
        self.request: ReplanRequest | None = None  # the one a plan is awaited for
        self.request_id = 0
        self.replans = 0
        self.stalled = 0  # replans since the last action that went as planned
        self.plan: Plan | None = None
        self.next_index = 0
        self.awaiting: tuple[str, float] | None = None  # (dispatch id, deadline)
        self.pending_events: list[GroundAtom] = []
        self.handled: set[str] = set()  # "dispatch id/status" of the results judged
        self.authorized: dict[str, str] = {}  # dispatch id -> its step: the only results taken
        self.sensed_once = False
        self.announced = 0.0
        self.now = 0.0
        self._plains: dict[str, tuple[Any, Any]] = {}  # see _plain
        self._kept: dict[str, Any] = {}  # the session entries as memory_changes last gave them
        self._added: dict[str, Any] = {}  # authorizations and judged results since then

    # -- inputs --------------------------------------------------------------------------
    def start(self, now: float) -> list[Outgoing]:
        """Every node is up and the robot has sensed: the first plan (or the reaction to an early event)."""
        self.now = now
        if self.phase is not Phase.STARTING:
            return []
        return self.react_to_events([]) if self.pending_events else self.request_plan("initial plan")

    def on_plan(self, plan: Plan, now: float) -> list[Outgoing]:
        self.now = now
        if plan.request_id != self.request_id or self.phase is not Phase.PLANNING:
            return []  # an answer to an older request, or a re-delivered one
        self.plan = plan
        if plan.status != "solved":
            return self.finish("no-plan", plan.message or plan.status)
        return self.authorize(0)

    def on_result(self, result: ActionResult, now: float) -> list[Outgoing]:
        """Judge an action's outcome (a result may come twice: re-delivered, re-sent, or after its time-out)."""
        self.now = now
        key = f"{result.dispatch_id}/{result.status}"
        if key in self.handled or self.phase is Phase.FINISHED:
            return []
        if self.authorized.get(result.dispatch_id) != result.step.text() or not _names_its_step(result):
            self.refuse(f"a result for {result.dispatch_id} {result.step.text()} (plan {result.plan_id}, step "
                        f"{result.index}), which monitoring never authorized")
            return []
        self.handled.add(key)
        self._added[HANDLED + key] = True
        sensed = _facts(result.sensed)
        if sensed is not None:
            self.pending_events += self.belief.new_events(sensed)
        differences: list[str] = []
        if result.status == "succeeded":
            differences = self.belief.action_succeeded(result.step.name, result.step.args, sensed)
        elif sensed is not None:
            differences = self.belief.sensed(sensed)
        if self.awaiting is None or result.dispatch_id != self.awaiting[0]:
            return self.late_result(result, differences)
        self.awaiting = None
        return self.judge(result, differences)

    def on_state(self, snapshot: StateSnapshot, now: float) -> list[Outgoing]:
        self.now = now
        sensed = _facts(snapshot) or frozenset()
        self.sensed_once = True
        self.pending_events += self.belief.new_events(sensed)
        if self.awaiting is not None and self.pending_events and self.limits.stop_on_event:
            return self.interrupt_action(sensed)
        if self.awaiting is not None:
            return []  # the action's own result brings the sensed state it left behind
        self.belief.sensed(sensed)
        if self.pending_events and self.phase is Phase.PLANNING:
            return self.react_to_events([])
        return []

    def on_timer(self, now: float) -> list[Outgoing]:
        """An action whose result never came counts as timed out; a long silence is broken."""
        self.now = now
        if self.awaiting and now > self.awaiting[1]:
            self.log("no result for the dispatched action: treating it as timed out")
            self.awaiting = None
            return self.replan("no action result arrived")
        return self.announce_again()

    # -- decisions -----------------------------------------------------------------------
    def announce_again(self) -> list[Outgoing]:
        """The status (and the pending request) once more when nothing was announced for a while.

        A reader swamped by a flood may have lost the sample; each node answers a repeated
        announcement with what it already sent for it (the plan, the dispatch, the result), so
        the session goes on from where the lost message left it, nothing done twice.
        """
        if self.status is None or self.phase is Phase.FINISHED or self.now - self.announced < self.limits.reannounce:
            return []
        self.announced = self.now
        out = [Outgoing(topics.REPLAN_REQUEST, self.request, again=True)] if (
            self.phase is Phase.PLANNING and self.request is not None) else []
        return out + [Outgoing(topics.STATUS, self.status, again=True)]

    def announce(self, outcome: str = "", message: str = "") -> Outgoing:
        plan_id = self.plan.plan_id if self.plan else 0
        self.status = Status(self.phase.value, plan_id, self.next_index, self.replans, outcome, message)
        self.announced = self.now
        return Outgoing(topics.STATUS, self.status)

    def request_plan(self, reason: str) -> list[Outgoing]:
        self.phase = Phase.PLANNING
        self.awaiting = None
        self.request_id += 1
        self.request = ReplanRequest(self.request_id, reason, snapshot_of(self.belief.state))
        return [Outgoing(topics.REPLAN_REQUEST, self.request), self.announce(message=reason)]  # the planner first

    def replan(self, reason: str) -> list[Outgoing]:
        self.replans += 1
        self.stalled += 1
        if self.stalled > self.limits.max_replans:
            return self.finish("gave-up", f"{self.limits.max_replans} replans in a row without progress; last: {reason}")
        self.log(f"replanning: {reason}")
        return self.request_plan(reason)

    def finish(self, outcome: str, message: str) -> list[Outgoing]:
        self.phase = Phase.FINISHED
        self.awaiting = None
        self.log(f"session finished: {outcome} ({message})")
        return [self.announce(outcome, message)]

    def authorize(self, index: int) -> list[Outgoing]:
        assert self.plan is not None
        self.next_index = index
        if index >= len(self.plan.steps):
            if self.belief.goals_hold():
                return self.finish("goal-reached", f"all goals hold after {len(self.plan.steps)} step(s) of plan "
                                   f"{self.plan.plan_id}")
            return self.replan("the plan ended before the goals")
        step = self.plan.steps[index]
        self.phase = Phase.EXECUTING
        ident = dispatch_id(self.plan.plan_id, index)
        self.authorized[ident] = self._added[AUTHORIZED + ident] = step.text()
        self.awaiting = (ident, self.now + self.limits.result_deadline)
        # The authorization first, the prediction made only once it is out: the robot should not
        # wait for introspection (a prediction is one simulated action).
        return [self.announce(message=f"next: {step.text()}"),
                Outgoing(topics.EXPECTED_STATE, functools.partial(self.expected, self.belief.state,
                                                                    self.plan.plan_id, index, step))]

    def expected(self, belief: WorldState, plan_id: int, index: int, step: Step) -> ExpectedState | None:
        """What step ``index`` of plan ``plan_id`` should leave behind, from the belief it was authorized in."""
        predicted = self.belief.task.apply(belief, step.name, step.args)
        if predicted is None:
            return None
        return ExpectedState(plan_id, index, [list(f) for f in sorted(predicted.facts)])

    def late_result(self, result: ActionResult, differences: list[str]) -> list[Outgoing]:
        """A result that arrives after its time-out still changed the world."""
        if self.phase is Phase.PLANNING and self.pending_events:
            return self.react_to_events(differences)
        if self.phase is Phase.PLANNING and result.status == "succeeded":
            return self.request_plan(f"late result of {result.step.text()} changed the state")
        return []

    def judge(self, result: ActionResult, differences: list[str]) -> list[Outgoing]:
        assert self.plan is not None
        step = result.step
        if result.status == "rejected":  # it would fail the same way after any replan
            return self.finish("rejected", f"{step.text()} cannot be performed: {result.message}")
        if self.pending_events:
            return self.react_to_events(differences)
        detail = f"; sensed {' '.join(differences)}" if differences else ""
        if result.status != "succeeded":
            return self.replan(f"{step.text()} {result.status}: {result.message}{detail}")
        if not differences:  # the world is as predicted: the rest of a valid plan is still valid
            self.stalled = 0
            return self.authorize(result.index + 1)
        verdict = self.belief.remaining_plan_holds(self.plan.steps[result.index + 1:])
        if verdict.keep_plan:
            return self.authorize(result.index + 1)
        return self.replan(f"mismatch after {step.text()}: {verdict.reason}{detail}")

    def interrupt_action(self, sensed: frozenset[GroundAtom]) -> list[Outgoing]:
        """An exogenous event sensed while an action is in flight stops it, as a therapist stops the
        exercise when the child walks away: monitoring no longer waits for it (the robot cancels it,
        without its effects) and plans the recovery now; the new plan does the step again if needed."""
        assert self.awaiting is not None
        step = self.authorized.get(self.awaiting[0], self.awaiting[0])
        self.awaiting = None
        return self.react_to_events(self.belief.sensed(sensed), during=step)

    def react_to_events(self, differences: list[str], during: str = "") -> list[Outgoing]:
        """The paper's reaction to an exogenous event: no (can-continue), then a new plan."""
        events = sorted(set(self.pending_events))
        self.pending_events = []
        self.belief.interrupt()
        detail = f"; sensed {' '.join(differences)}" if differences else ""
        stopped = f" during {during}, which is stopped" if during else ""
        return self.replan(f"exogenous event {' '.join(atom_text(e) for e in events)}{stopped}: the nominal flow is "
                           f"interrupted (can-continue removed){detail}")

    # -- memory ----------------------------------------------------------------------------
    def memory(self) -> dict[str, Any]:
        """What a restart must find (JSON): the session, and one entry per authorization and per
        judged result (they grow with the session; an entry each, so that a line does not)."""
        return {**self._session_entries(),
                **{AUTHORIZED + ident: step for ident, step in self.authorized.items()},
                **{HANDLED + key: True for key in self.handled}}

    def memory_changes(self) -> dict[str, Any]:
        """The entries of :meth:`memory` changed since the last call: the node keeps them before
        every announcement (the plan, for one, is written when it is new, not at every action)."""
        entries = self._session_entries()
        changes = {name: value for name, value in entries.items()
                   if (kept := self._kept.get(name, _UNSET)) is not value and kept != value}
        changes.update(self._added)
        self._kept, self._added = entries, {}
        return changes

    def _session_entries(self) -> dict[str, Any]:
        return {
            "phase": self.phase.value,
            "status": self._plain("status", self.status),
            "request_id": self.request_id,
            "replans": self.replans,
            "stalled": self.stalled,
            "plan": self._plain("plan", self.plan),
            "next_index": self.next_index,
            "awaiting": self.awaiting[0] if self.awaiting else None,
            "pending_events": [list(e) for e in self.pending_events],
            "belief": self._plain("belief", self.belief.state, snapshot_of),
        }

    def _plain(self, name: str, value: Any, view: Callable[[Any], Any] = lambda value: value) -> Any:
        """The JSON form of an immutable value, made once per value: the plan is kept at every
        action, the belief again when a plan comes (one conversion each, spared)."""
        if value is None:
            return None
        made = self._plains.get(name)
        if made is None or made[0] is not value:
            made = self._plains[name] = (value, to_plain(view(value)))
        return made[1]

    def resume(self, memory: dict[str, Any], now: float) -> list[Outgoing]:
        """Take the session up where a previous run of monitoring left it; announce it again."""
        self.now = now
        self.phase = Phase(memory["phase"])
        self.request_id, self.replans, self.stalled = memory["request_id"], memory["replans"], memory["stalled"]
        self.plan = from_dict(Plan, memory["plan"]) if memory["plan"] else None
        self.next_index = memory["next_index"]
        if memory["awaiting"]:
            self.awaiting = (memory["awaiting"], now + self.limits.result_deadline)
        self.pending_events = [tuple(e) for e in memory["pending_events"]]
        self.handled = {name[len(HANDLED):] for name in memory if name.startswith(HANDLED)}
        self.authorized = {name[len(AUTHORIZED):]: step for name, step in memory.items() if name.startswith(AUTHORIZED)}
        self.belief.state = state_of(from_dict(StateSnapshot, memory["belief"]))
        self.sensed_once = True
        self.log(f"restarted: resuming the session in phase {self.phase.value}, plan step {self.next_index + 1}")
        out = []
        if memory["status"]:
            self.status = from_dict(Status, memory["status"])
            self.announced = now
            out.append(Outgoing(topics.STATUS, self.status))
        if self.phase is Phase.PLANNING:
            self.request = ReplanRequest(self.request_id, "resumed after a restart", snapshot_of(self.belief.state))
            out.append(Outgoing(topics.REPLAN_REQUEST, self.request))
        return out
