"""Execution's decisions without ROS: send the step monitoring authorizes, one at a time, and time it out.

Execution holds the plans and follows monitoring's status: it dispatches step
``next_index`` of the plan the status names, never two at once, and a step at
most once (its dispatch id is deterministic). When monitoring says the same
status again (a reader may have lost a message in a flood, or restarted), the
action still in flight is sent again and the result of one already done is sent
again, so the session goes on from the lost message and nothing is done twice.
An action whose result does not come within ``timeout`` seconds ends with a
``timeout`` result of execution's own.
"""

from __future__ import annotations

from collections.abc import Callable

from pelea_py.core import topics
from pelea_py.core.authorization import authorized_step
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import ActionDispatch, ActionResult, Plan, Status, dispatch_id

#: Results kept to be sent again (the last few dispatches are all a repeated status can name).
KEPT_RESULTS = 16


class ExecutionDecisions:
    """The dispatches of one session; every ``on_*`` returns what to publish, in order."""

    def __init__(self, timeout: float, log: Callable[[str], None] = lambda text: None) -> None:
        self.timeout = timeout
        self.log = log
        self.plans: dict[int, Plan] = {}
        self.status: Status | None = None
        self.dispatched: set[str] = set()
        self.in_flight: tuple[ActionDispatch, float] | None = None  # (dispatch, deadline)
        self.results: dict[str, ActionResult] = {}  # dispatch id -> its result, for a repeated status

    def on_plan(self, plan: Plan, now: float) -> list[Outgoing]:
        # A plan id names one plan for good: a restarted decision support may answer an
        # already answered request again, and that second answer must not change the steps.
        self.plans.setdefault(plan.plan_id, plan)
        return self.dispatch_if_authorized(now)

    def on_status(self, status: Status, now: float) -> list[Outgoing]:
        repeated = self.status == status
        self.status = status
        return (self.answer_again() if repeated else []) + self.dispatch_if_authorized(now)

    def on_result(self, result: ActionResult, now: float) -> list[Outgoing]:
        if result.dispatch_id not in self.dispatched:
            return []  # not an action this node sent
        self.results[result.dispatch_id] = result
        while len(self.results) > KEPT_RESULTS:
            self.results.pop(next(iter(self.results)))
        if self.in_flight and self.in_flight[0].dispatch_id == result.dispatch_id:
            self.in_flight = None
            return self.dispatch_if_authorized(now)  # the next authorization may have come first
        return []

    def on_timer(self, now: float) -> list[Outgoing]:
        """The action in flight past its deadline ends with a ``timeout`` result."""
        if self.in_flight is None or now < self.in_flight[1]:
            return []
        dispatch, _ = self.in_flight
        self.in_flight = None
        self.log(f"{dispatch.step.text()} timed out after {self.timeout:g} s")
        return [Outgoing(topics.ACTION_RESULT, ActionResult(
            dispatch.dispatch_id, dispatch.plan_id, dispatch.index, dispatch.step, "timeout",
            f"no result within {self.timeout:g} s"))]

    def answer_again(self) -> list[Outgoing]:
        """Monitoring said the same again: what it authorized may not have reached it, or us."""
        status = self.status
        if status is None or status.phase != "executing":
            return []
        ident = dispatch_id(status.plan_id, status.next_index)
        if ident in self.results:
            return [Outgoing(topics.ACTION_RESULT, self.results[ident], again=True)]
        if self.in_flight is not None and self.in_flight[0].dispatch_id == ident:
            return [Outgoing(topics.ACTION_DISPATCH, self.in_flight[0], again=True)]
        return []

    def dispatch_if_authorized(self, now: float) -> list[Outgoing]:
        if self.in_flight is not None:
            return []
        authorized = authorized_step(self.status, self.plans)
        if authorized is None or authorized[0] in self.dispatched:
            return []
        ident, index, step = authorized
        assert self.status is not None
        dispatch = ActionDispatch(ident, self.status.plan_id, index, step)
        self.dispatched.add(ident)
        self.in_flight = (dispatch, now + self.timeout)
        return [Outgoing(topics.ACTION_DISPATCH, dispatch)]
