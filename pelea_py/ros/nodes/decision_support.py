"""DECISION SUPPORT's node: :class:`pelea_py.core.decision_support.DecisionSupportDecisions` on its topics.

Every request is planned cold, in this process, by the planner chain the
``planner`` parameter names (:mod:`pelea_py.planners.chain`: Kairos first,
unified-planning's planners behind it); the plan message names the engine that
served and the time it took. The answers are kept in node memory before they are
sent, and a search's memory is freed once the answer is out.
"""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.decision_support import DecisionSupportDecisions
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import ReplanRequest
from pelea_py.planners.chain import PlannerChain
from pelea_py.ros.node import PeleaNode, run_node


class DecisionSupportNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("decision_support")
        engine = self.param("planner")
        self.planner = PlannerChain(self.param("domain"), self.param("problem"), engine=engine,
                                    timeout=float(self.param("planner_timeout")))
        self.told: list[str] = []  # the decisions' log lines, written once their messages are out
        self.decisions = DecisionSupportDecisions(self.planner, engine or "auto", log=self.told.append)
        self.node_memory()
        resumed = self.decisions.resume(self.recall_memory() or {})
        self.listen(topics.REPLAN_REQUEST, self.on_request)
        self.publisher(topics.PLAN)
        self.tell(resumed)  # restarted: the latched plan died with the previous process; readers may need it
        self.log.info(f"ready: planners {', '.join(self.planner.engine_chain())}")

    def on_request(self, request: ReplanRequest) -> None:
        self.tell(self.decisions.on_request(request))
        self.planner.release()  # the search's memory freed once the answer is out, not on its way

    def tell(self, messages: list[Outgoing]) -> None:
        changes, dropped = self.decisions.memory_changes()
        try:
            self.emit(messages, keep=changes or None, drop=dropped)
        finally:
            for line in self.told:
                self.log.info(line)
            self.told.clear()


def main() -> None:
    run_node(DecisionSupportNode)


if __name__ == "__main__":
    main()
