"""EXECUTION: sends the action monitoring authorizes, one at a time, and enforces its time-out.

It keeps no memory of its own but the numbers of the messages it took (so that a
replayed one is refused after a restart too): restarted, it receives the latched plan and
status and sends the authorized action again under the same dispatch id, which
the robot performs at most once. The same happens when monitoring announces a
status again (a reader may have lost a message in a flood): the action still
in flight is sent again, and the result of one already done is sent again, so
the session goes on from the lost message and nothing is done twice.
"""

from __future__ import annotations

import time

from pelea_py.core.payloads import ActionDispatch, ActionResult, Plan, Status, dispatch_id
from pelea_py.ros.node import PeleaNode, run_node

#: Results kept to be sent again (the last few dispatches are all a repeated status can name).
KEPT_RESULTS = 16


class Execution(PeleaNode):
    """Holds the plans; dispatches step ``next_index`` of the plan monitoring says is active."""

    def __init__(self) -> None:
        super().__init__("execution")
        self.remember_senders()  # no other memory: only which messages it took
        self.timeout = float(self.param("action_timeout"))
        self.plans: dict[int, Plan] = {}
        self.status: Status | None = None
        self.dispatched: set[str] = set()
        self.in_flight: tuple[ActionDispatch, float] | None = None
        self.results: dict[str, ActionResult] = {}  # dispatch id -> its result, for a repeated status
        self.listen("/pelea/plan", self.on_plan)
        self.publisher("/pelea/action_dispatch")
        self.publisher("/pelea/action_result")
        self.listen("/pelea/status", self.on_status)
        self.listen("/pelea/action_result", self.on_result)
        self.create_timer(0.1, self.check_timeout)  # time-outs are seconds; each wake-up costs the node CPU

    def on_plan(self, plan: Plan) -> None:
        # A plan id names one plan for good: a restarted decision support may answer an
        # already answered request again, and that second answer must not change the steps.
        self.plans.setdefault(plan.plan_id, plan)
        self.dispatch_if_authorized()

    def on_status(self, status: Status) -> None:
        repeated = self.status == status
        self.status = status
        if repeated:
            self.answer_again()
        self.dispatch_if_authorized()

    def answer_again(self) -> None:
        """Monitoring said the same again: what it authorized may not have reached it, or us."""
        status = self.status
        if status is None or status.phase != "executing":
            return
        ident = dispatch_id(status.plan_id, status.next_index)
        if ident in self.results:
            self.send("/pelea/action_result", self.results[ident], again=True)
        elif self.in_flight is not None and self.in_flight[0].dispatch_id == ident:
            self.send("/pelea/action_dispatch", self.in_flight[0], again=True)

    def on_result(self, result: ActionResult) -> None:
        if result.dispatch_id not in self.dispatched:
            return  # not an action this node sent
        self.results[result.dispatch_id] = result
        while len(self.results) > KEPT_RESULTS:
            self.results.pop(next(iter(self.results)))
        if self.in_flight and self.in_flight[0].dispatch_id == result.dispatch_id:
            self.in_flight = None
            self.dispatch_if_authorized()  # the next authorization may have come first

    def dispatch_if_authorized(self) -> None:
        status = self.status
        if status is None or status.phase != "executing" or self.in_flight is not None:
            return
        plan = self.plans.get(status.plan_id)
        if plan is None or status.next_index >= len(plan.steps):
            return
        ident = dispatch_id(plan.plan_id, status.next_index)
        if ident in self.dispatched:
            return
        dispatch = ActionDispatch(ident, plan.plan_id, status.next_index, plan.steps[status.next_index])
        self.dispatched.add(ident)
        self.in_flight = (dispatch, time.monotonic() + self.timeout)
        self.send("/pelea/action_dispatch", dispatch)

    def check_timeout(self) -> None:
        if self.in_flight is None or time.monotonic() < self.in_flight[1]:
            return
        dispatch, _ = self.in_flight
        self.in_flight = None
        self.log.warning(f"{dispatch.step.text()} timed out after {self.timeout:g} s")
        self.send(
            "/pelea/action_result",
            ActionResult(dispatch.dispatch_id, dispatch.plan_id, dispatch.index, dispatch.step, "timeout",
                         f"no result within {self.timeout:g} s"),
        )


def main() -> None:
    run_node(Execution)


if __name__ == "__main__":
    main()
