"""DECISION SUPPORT: plans from the state monitoring sends.

Every request is planned cold, in this process (:mod:`pelea_py.replanner`:
Kairos first, unified-planning's planners behind it); the plan message names the
engine that served and the time it took.
"""

from __future__ import annotations

from pelea_py.core.codec import from_dict, to_plain
from pelea_py.core.payloads import Plan, ReplanRequest, Step, state_of
from pelea_py.planners.kairos import Replanner
from pelea_py.planners.up_engines import describe_error
from pelea_py.ros.node import PeleaNode, run_node

#: Answered requests whose plans are kept, to be sent again when asked again.
KEPT_PLANS = 16
#: The memory entry of one answered request is named this, then the request's number.
ANSWERED = "answered "


class DecisionSupport(PeleaNode):
    """Answers every replan request with a validated plan (or a clear no-plan)."""

    def __init__(self) -> None:
        super().__init__("decision_support")
        engine = self.param("planner")
        self.replanner = Replanner(self.param("domain"), self.param("problem"), engine=engine,
                                   timeout=float(self.param("planner_timeout")))
        self.node_memory()
        memory = self.recall_memory() or {}
        self.answered: dict[int, Plan] = dict(sorted(
            (int(name[len(ANSWERED):]), from_dict(Plan, plan)) for name, plan in memory.items() if name.startswith(ANSWERED)))
        self.listen("/pelea/replan_request", self.on_request)
        self.publisher("/pelea/plan")
        if self.answered:  # restarted: the latched plan died with the previous process; readers may need it
            self.send("/pelea/plan", self.answered[max(self.answered)], again=True)
        self.log.info(f"ready: planners {', '.join(self.replanner.engine_chain())}")

    def on_request(self, request: ReplanRequest) -> None:
        """Plan a request never answered; one already answered gets its plan again, never a new one.

        Whatever its number: no id — however large — makes a later request wait, and an
        old request asked again (a re-announcement, a restart) cannot change a plan.
        """
        if request.request_id in self.answered:  # asked again: the plan may have been lost on its way
            self.send("/pelea/plan", self.answered[request.request_id], again=True)
            return
        try:
            outcome = self.replanner.plan(state_of(request.state))
        except Exception as error:  # a planner crash is an outcome, not the end of the node
            self.answer(request, "error", [], self.replanner.engine or "auto", 0.0, f"planner failed: {describe_error(error)}")
            return
        if outcome.steps is None:
            self.answer(request, "no-plan", [], outcome.engine, outcome.seconds, f"no plan: {outcome.why or outcome.status}")
            return
        steps = list(outcome.steps)
        self.answer(request, "solved", steps, outcome.engine, outcome.seconds, request.reason)

    def answer(self, request: ReplanRequest, status: str, steps: list[Step], engine: str, seconds: float,
               message: str) -> None:
        # One plan per request, numbered after it, so a restarted node never reuses an id.
        plan = Plan(request.request_id, request.request_id, status, steps, engine, seconds, message)
        self.answered[request.request_id] = plan
        forgotten = []
        while len(self.answered) > KEPT_PLANS:
            forgotten.append(min(self.answered))
            del self.answered[forgotten[-1]]
        # Before it is out; one entry per plan: the line is this plan, not every plan kept.
        self.keep_memory({f"{ANSWERED}{request.request_id}": to_plain(plan)}, drop=[f"{ANSWERED}{k}" for k in forgotten])
        self.send("/pelea/plan", plan)
        self.replanner.release()  # the search's memory freed once the answer is out, not on its way
        self.log.info(f"plan {plan.plan_id}: {status}, {len(steps)} steps by {engine} in {seconds:.4f} s")


def main() -> None:
    run_node(DecisionSupport)


if __name__ == "__main__":
    main()
