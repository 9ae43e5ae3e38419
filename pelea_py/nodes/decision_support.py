"""DECISION SUPPORT: plans from the state monitoring sends.

Every request is planned cold, in this process (:mod:`pelea_py.replanner`:
Kairos first, unified-planning's planners behind it); the plan message names the
engine that served and the time it took.
"""

from __future__ import annotations

from pelea_py.memory import NodeMemory
from pelea_py.messages import Plan, ReplanRequest, Step, state_of
from pelea_py.replanner import Replanner
from pelea_py.ros import PeleaNode, run_node


class DecisionSupport(PeleaNode):
    """Answers every replan request with a validated plan (or a clear no-plan)."""

    def __init__(self) -> None:
        super().__init__("decision_support")
        engine = self.param("planner")
        self.replanner = Replanner(self.param("domain"), self.param("problem"), engine=engine,
                                   timeout=float(self.param("planner_timeout")))
        self.memory = NodeMemory(self.param("memory_dir"), "decision_support")
        self.answered = int((self.memory.recall() or {}).get("answered", 0))
        self.listen("/pelea/replan_request", self.on_request)
        self.publisher("/pelea/plan")
        self.get_logger().info(f"ready: planners {', '.join(self.replanner.engine_chain())}")

    def on_request(self, request: ReplanRequest) -> None:
        if request.request_id <= self.answered:
            return  # the latched request, seen again after a restart: its plan is out already
        try:
            outcome = self.replanner.plan(state_of(request.state))
        except Exception as error:  # a planner crash is an outcome, not the end of the node
            self.answer(request, "error", [], self.replanner.engine or "auto", 0.0, f"planner failed: {error}")
            return
        if outcome.steps is None:
            self.answer(request, "no-plan", [], outcome.engine, outcome.seconds, f"no plan: {outcome.status}")
            return
        steps = [Step(name, list(args)) for name, args in outcome.steps]
        self.answer(request, "solved", steps, outcome.engine, outcome.seconds, request.reason)

    def answer(self, request, status, steps, engine, seconds, message) -> None:
        # One plan per request, numbered after it, so a restarted node never reuses an id.
        plan = Plan(request.request_id, request.request_id, status, steps, engine, seconds, message)
        self.send("/pelea/plan", plan)
        self.get_logger().info(f"plan {plan.plan_id}: {status}, {len(steps)} steps by {engine} in {seconds:.4f} s")
        self.answered = request.request_id
        self.memory.keep({"answered": self.answered})


def main() -> None:
    run_node(DecisionSupport)


if __name__ == "__main__":
    main()
