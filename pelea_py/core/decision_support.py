"""Decision support's decisions without ROS: one plan per replan request, never a second one.

Every request is planned from the state it carries (through the planner port:
:class:`pelea_py.ports.planner.Planner`), and the answer is numbered after the
request, so a restarted decision support never reuses a plan id. A request
already answered — asked again because the plan may have been lost on its way, or
after a restart — gets the same plan again, never a new one: an old request asked
again cannot change a plan. The last answers are kept in the node's memory
(:meth:`DecisionSupportDecisions.memory_changes`) before they are sent.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from pelea_py.core import topics
from pelea_py.core.codec import from_dict, to_plain
from pelea_py.core.counters import ran_out
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import Plan, ReplanRequest, Step, state_of
from pelea_py.errors import describe_error

if TYPE_CHECKING:  # the port: planners implement it, decision support only calls it
    from pelea_py.ports.planner import Planner

#: Answered requests whose plans are kept, to be sent again when asked again.
KEPT_PLANS = 16
#: The memory entry of one answered request is named this, then the request's number.
ANSWERED = "answered "


class DecisionSupportDecisions:
    """Answers every replan request with a validated plan (or a clear no-plan); returns what to publish."""

    def __init__(self, planner: Planner, engine: str = "auto", log: Callable[[str], None] = lambda text: None) -> None:
        self.planner = planner
        self.engine = engine  # the name an answer gives when the planner itself failed
        self.log = log
        self.answered: dict[int, Plan] = {}
        self._changes: dict[str, Any] = {}
        self._dropped: list[str] = []

    def resume(self, memory: dict[str, Any]) -> list[Outgoing]:
        """The answers a previous run kept; the latest one again (the latched plan died with it)."""
        self.answered = dict(sorted((int(name[len(ANSWERED):]), from_dict(Plan, plan))
                                    for name, plan in memory.items() if name.startswith(ANSWERED)))
        return [Outgoing(topics.PLAN, self.answered[max(self.answered)], again=True)] if self.answered else []

    def on_request(self, request: ReplanRequest) -> list[Outgoing]:
        """Plan a request never answered; one already answered gets its plan again, never a new one.

        Whatever its number: no id — however large — makes a later request wait, and an
        old request asked again (a re-announcement, a restart) cannot change a plan.
        """
        if request.request_id in self.answered:  # asked again: the plan may have been lost on its way
            return [Outgoing(topics.PLAN, self.answered[request.request_id], again=True)]
        state = state_of(request.state)
        try:
            outcome = self.planner.plan(state)
        except Exception as error:  # a planner crash is an outcome, not the end of the node
            return self.answer(request, "error", [], self.engine, 0.0, f"planner failed: {describe_error(error)}")
        if outcome.steps is None:
            why = "; ".join(part for part in (ran_out(state), outcome.why or outcome.status) if part)
            return self.answer(request, "no-plan", [], outcome.engine, outcome.seconds, f"no plan: {why}")
        return self.answer(request, "solved", list(outcome.steps), outcome.engine, outcome.seconds, request.reason)

    def answer(self, request: ReplanRequest, status: str, steps: list[Step], engine: str, seconds: float,
               message: str) -> list[Outgoing]:
        # One plan per request, numbered after it, so a restarted node never reuses an id.
        plan = Plan(request.request_id, request.request_id, status, steps, engine, seconds, message)
        self.answered[request.request_id] = plan
        while len(self.answered) > KEPT_PLANS:
            oldest = min(self.answered)
            del self.answered[oldest]
            self._dropped.append(f"{ANSWERED}{oldest}")
        # One entry per plan: the memory's line is this plan, not every plan kept.
        self._changes[f"{ANSWERED}{request.request_id}"] = to_plain(plan)
        self.log(f"plan {plan.plan_id}: {status}, {len(steps)} steps by {engine} in {seconds:.4f} s")
        return [Outgoing(topics.PLAN, plan)]

    def memory_changes(self) -> tuple[dict[str, Any], list[str]]:
        """(entries to keep, entries to forget) since the last call: kept before the answer is out."""
        changes, dropped = self._changes, self._dropped
        self._changes, self._dropped = {}, []
        return changes, dropped
