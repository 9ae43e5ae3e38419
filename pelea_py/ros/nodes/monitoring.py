"""MONITORING's node: keeps the believed state, checks every action's outcome, asks for new plans.

The decisions — phases, authorizations, replans and their reasons, the
cross-checks — are :class:`pelea_py.core.monitoring.MonitoringDecisions`,
a plain class the tests drive without ROS. This node wires it: topics in, its
messages out, the clock, and the session in node memory before every
announcement (killed and restarted, it announces its status again, sends its
pending request again and receives the results it missed from their writers).
"""

from __future__ import annotations

import time
from pathlib import Path

from pelea_py.core import topics
from pelea_py.core.belief import Belief
from pelea_py.core.monitoring import Limits, MonitoringDecisions, Phase
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.ros.node import PeleaNode, run_node


class MonitoringNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("monitoring")
        reannounce = float(self.param("reannounce_period"))
        if reannounce <= 0:
            raise ValueError("monitoring.reannounce_period must be a number of seconds above 0")
        limits = Limits(max_replans=int(self.param("max_replans")),
                        result_deadline=float(self.param("action_timeout")) * 2 + 5.0, reannounce=reannounce,
                        stop_on_event=bool(self.param("stop_on_event")))
        self.startup_wait = float(self.param("startup_wait"))
        nodes = self.param("wait_for_nodes")
        self.wait_for_nodes = {n.strip() for n in nodes.split(",") if n.strip()}
        self.wiring_done: float | None = None
        self.start_file = self.param("start_file")  # the launcher's word that the trace is wired
        self.told: list[str] = []  # the decisions' log lines, written once their messages are out
        # The topics first, the task after: discovery goes on in DDS's own threads while
        # unified-planning is imported and the PDDL read (most of a second) — the
        # session's start waits for the slower of the two, not for both one after the other.
        # No callback runs before this constructor has returned.
        for topic in (topics.REPLAN_REQUEST, topics.STATUS, topics.EXPECTED_STATE):
            self.publisher(topic)
        self.listen(topics.PLAN, lambda plan: self.tell(self.decisions.on_plan(plan, self.session_time())))
        self.listen(topics.ACTION_RESULT,
                    lambda result: self.tell(self.decisions.on_result(result, self.session_time()), keep=True))
        self.listen(topics.STATE, lambda state: self.tell(self.decisions.on_state(state, self.session_time())))
        self.create_timer(0.05, self.tick)
        from pelea_py.core.pddl_input import load_task  # unified-planning

        task = load_task(self.param("domain"), self.param("problem"))
        usecase = self.param("usecase")
        belief = Belief(task, UseCaseInfo.load(usecase) if usecase else UseCaseInfo.plain("pddl"))
        self.decisions = MonitoringDecisions(
            belief, limits, refuse=lambda reason: self.rejections.count(topics.ACTION_RESULT, reason),
            log=self.told.append)
        self.started = time.monotonic()  # startup_wait counts from here: the task is read
        self.node_memory()
        memory = self.recall_memory()
        if memory is not None:
            self.tell(self.decisions.resume(memory, self.session_time()))

    def tell(self, messages: list[Outgoing], keep: bool = False) -> None:
        """Publish the decisions' messages in order; the session is kept first if one announces it
        (``keep``: in any case — a result changes the belief even when nothing is announced), so
        that a restart resumes from what others were told."""
        announces = keep or any(m.topic == topics.STATUS and not m.again for m in messages)
        try:
            # What changed in the session since it was last kept (never the whole of it again).
            self.emit(messages, keep=self.decisions.memory_changes() if announces else None)
        finally:
            for line in self.told:
                self.log.info(line)
            self.told.clear()

    def tick(self) -> None:
        now = time.monotonic()
        if self.decisions.phase is Phase.STARTING:
            if self.peers_ready(now):
                self.tell(self.decisions.start(self.session_time()))
            return
        self.tell(self.decisions.on_timer(self.session_time()))

    def peers_ready(self, now: float) -> bool:
        """Every node of the run discovered (and a moment for their endpoints to match), the robot sensed once.

        Plans and requests are latched, but dispatches and commands are not: a session that
        started before the run's trace matched every node would leave them out of it.
        """
        if self.wiring_done is None:
            mine = self.get_namespace()  # another session's nodes have the same names, elsewhere
            missing = self.wait_for_nodes - {n for n, ns in self.get_node_names_and_namespaces() if ns == mine}
            waiting_for_trace = self.start_file and not Path(self.start_file).exists()
            if (missing or waiting_for_trace) and now - self.started < self.startup_wait:
                return False
            self.wiring_done = now
        # Plans, status, dispatches and commands are latched and results re-delivered, so a late
        # match loses nothing; a quarter second lets the endpoints that are still matching settle.
        return now - self.wiring_done >= 0.25 and (self.decisions.sensed_once or now - self.started > self.startup_wait)


def main() -> None:
    run_node(MonitoringNode)


if __name__ == "__main__":
    main()
