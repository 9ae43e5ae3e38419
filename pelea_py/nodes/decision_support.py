"""DECISION SUPPORT: plans from the state monitoring sends, through unified-planning."""

from __future__ import annotations

from pelea_py.messages import Plan, ReplanRequest, Step, state_of
from pelea_py.pddl_input import load_task
from pelea_py.planning import solve
from pelea_py.ros import PeleaNode, run_node


class DecisionSupport(PeleaNode):
    """Answers every replan request with a validated plan (or a clear no-plan)."""

    def __init__(self) -> None:
        super().__init__("decision_support")
        self.task = load_task(self.param("domain", ""), self.param("problem", ""))
        engine = self.param("planner", "auto")
        self.engine = None if engine == "auto" else engine
        self.timeout = float(self.param("planner_timeout", 60.0))
        self.listen("/pelea/replan_request", self.on_request)
        self.get_logger().info(f"ready: planner {engine}")

    def on_request(self, request: ReplanRequest) -> None:
        problem = self.task.problem_from(state_of(request.state))
        try:
            outcome = solve(problem, engine=self.engine, timeout=self.timeout)
        except Exception as error:  # a planner crash is an outcome, not the end of the node
            self.answer(request, "error", [], self.engine or "auto", 0.0, f"planner failed: {error}")
            return
        if outcome.steps is None:
            self.answer(request, "no-plan", [], outcome.engine, outcome.seconds, f"planner says {outcome.status}")
            return
        steps = [Step(name, list(args)) for name, args in outcome.steps]
        self.answer(request, "solved", steps, outcome.engine, outcome.seconds, request.reason)

    def answer(self, request, status, steps, engine, seconds, message) -> None:
        # One plan per request, numbered after it, so a restarted node never reuses an id.
        plan = Plan(request.request_id, request.request_id, status, steps, engine, seconds, message)
        self.get_logger().info(f"plan {plan.plan_id}: {status}, {len(steps)} steps in {seconds:.3f} s")
        self.send("/pelea/plan", plan)


def main() -> None:
    run_node(DecisionSupport)


if __name__ == "__main__":
    main()
