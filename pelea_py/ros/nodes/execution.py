"""EXECUTION's node: :class:`pelea_py.core.execution.ExecutionDecisions` on its topics, with a clock.

It keeps no memory of its own but the numbers of the messages it took (so that a
replayed one is refused after a restart too): restarted, it receives the latched
plan and status and sends the authorized action again under the same dispatch id,
which the robot performs at most once.
"""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.execution import ExecutionDecisions
from pelea_py.ros.node import PeleaNode, run_node


class ExecutionNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("execution")
        self.remember_senders()  # no other memory: only which messages it took
        self.decisions = ExecutionDecisions(float(self.param("action_timeout")), log=self.log.warning)
        self.listen(topics.PLAN, lambda plan: self.emit(self.decisions.on_plan(plan, self.session_time())))
        self.publisher(topics.ACTION_DISPATCH)
        self.publisher(topics.ACTION_RESULT)
        self.listen(topics.STATUS, lambda status: self.emit(self.decisions.on_status(status, self.session_time())))
        self.listen(topics.ACTION_RESULT, lambda result: self.emit(self.decisions.on_result(result, self.session_time())))
        # Time-outs are seconds; each wake-up costs the node CPU.
        self.create_timer(0.1, lambda: self.emit(self.decisions.on_timer(self.session_time())))


def main() -> None:
    run_node(ExecutionNode)


if __name__ == "__main__":
    main()
