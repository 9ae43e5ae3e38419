"""MONITORING: keeps the believed state, checks every action's outcome, asks for new plans.

Monitoring is the session's authority: it authorizes each action (execution
dispatches step ``next_index`` of the plan named in ``/pelea/status``), so no
action is dispatched while it is deciding to replan, and every replan has a
reason that the trace records.

Being the authority, it keeps its session (belief, plan, step, handled results)
in its node memory before each announcement. Killed and restarted, it takes
the session up where the memory left it: it announces its status again, sends
its pending request again, and receives the results it missed from their
writers (results are re-delivered to a new reader; a handled one is ignored).
"""

from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from pelea_py.memory import NodeMemory
from pelea_py.messages import (
    ActionResult,
    ExpectedState,
    Plan,
    ReplanRequest,
    StateSnapshot,
    Status,
    from_dict,
    snapshot_of,
    state_of,
)
from pelea_py.monitor import Monitor
from pelea_py.nodes.execution import dispatch_id
from pelea_py.pddl_input import load_task
from pelea_py.ros import PeleaNode, run_node
from pelea_py.state import atom_text
from pelea_py.usecase import UseCaseInfo


def _facts(snapshot: StateSnapshot | None):
    return None if snapshot is None else frozenset(tuple(f) for f in snapshot.facts if f)


class Monitoring(PeleaNode):
    def __init__(self) -> None:
        super().__init__("monitoring")
        task = load_task(self.param("domain"), self.param("problem"))
        usecase = self.param("usecase")
        self.monitor = Monitor(task, UseCaseInfo.load(usecase) if usecase else UseCaseInfo.plain("pddl"))
        self.max_replans = int(self.param("max_replans"))
        self.result_deadline = float(self.param("action_timeout")) * 2 + 5.0
        self.startup_wait = float(self.param("startup_wait"))
        nodes = self.param("wait_for_nodes")
        self.wait_for_nodes = {n.strip() for n in nodes.split(",") if n.strip()}
        self.wiring_done: float | None = None
        self.start_file = self.param("start_file")  # the launcher's word that the trace is wired
        self.phase = "starting"
        self.status: Status | None = None
        self.request_id = 0
        self.replans = 0
        self.stalled = 0  # replans since the last action that went as planned
        self.plan: Plan | None = None
        self.next_index = 0
        self.awaiting: tuple[str, float] | None = None
        self.pending_events: list = []
        self.handled: set[str] = set()
        self.started = time.monotonic()
        self.sensed_once = False
        self.memory = NodeMemory(self.param("memory_dir"), "monitoring")
        self.publisher("/pelea/replan_request")
        self.publisher("/pelea/status")
        self.publisher("/pelea/expected_state")
        memory = self.memory.recall()
        if memory is not None:
            self.resume(memory)
        self.listen("/pelea/plan", self.on_plan)
        self.listen("/pelea/action_result", self.on_result)
        self.listen("/pelea/state", self.on_state)
        self.create_timer(0.05, self.tick)

    # -- memory ----------------------------------------------------------------------------
    def keep(self) -> None:
        self.memory.keep({
            "phase": self.phase,
            "status": asdict(self.status) if self.status else None,
            "request_id": self.request_id,
            "replans": self.replans,
            "stalled": self.stalled,
            "plan": asdict(self.plan) if self.plan else None,
            "next_index": self.next_index,
            "awaiting": self.awaiting[0] if self.awaiting else None,
            "pending_events": [list(e) for e in self.pending_events],
            "handled": sorted(self.handled),
            "belief": asdict(snapshot_of(self.monitor.belief)),
        })

    def resume(self, memory: dict) -> None:
        """Take the session up where the previous run of this node left it."""
        self.phase = memory["phase"]
        self.request_id, self.replans, self.stalled = memory["request_id"], memory["replans"], memory["stalled"]
        self.plan = from_dict(Plan, memory["plan"]) if memory["plan"] else None
        self.next_index = memory["next_index"]
        if memory["awaiting"]:
            self.awaiting = (memory["awaiting"], time.monotonic() + self.result_deadline)
        self.pending_events = [tuple(e) for e in memory["pending_events"]]
        self.handled = set(memory["handled"])
        self.monitor.belief = state_of(from_dict(StateSnapshot, memory["belief"]))
        self.sensed_once = True
        self.get_logger().info(f"restarted: resuming the session in phase {self.phase}, plan step {self.next_index}")
        if memory["status"]:
            self.status = from_dict(Status, memory["status"])
            self.send("/pelea/status", self.status)
        if self.phase == "planning":
            self.send("/pelea/replan_request", ReplanRequest(self.request_id, "resumed after a restart",
                                                             snapshot_of(self.monitor.belief)))

    # -- session lifecycle -------------------------------------------------------------
    def tick(self) -> None:
        if self.phase == "starting" and self.peers_ready():
            if self.pending_events:
                self.react_to_events([])
            else:
                self.request_plan("initial plan")
        elif self.awaiting and time.monotonic() > self.awaiting[1]:
            self.get_logger().warning("no result for the dispatched action: treating it as timed out")
            self.awaiting = None
            self.replan("no action result arrived")

    def peers_ready(self) -> bool:
        """Every node of the run discovered (and a moment for their endpoints to match), the robot sensed once.

        Plans and requests are latched, but dispatches and commands are not: a session that
        started before the run's trace matched every node would leave them out of it.
        """
        now = time.monotonic()
        if self.wiring_done is None:
            missing = self.wait_for_nodes - set(self.get_node_names())
            waiting_for_trace = self.start_file and not Path(self.start_file).exists()
            if (missing or waiting_for_trace) and now - self.started < self.startup_wait:
                return False
            self.wiring_done = now
        # Plans, status, dispatches and commands are latched and results re-delivered, so a late
        # match loses nothing; a quarter second lets the endpoints that are still matching settle.
        return now - self.wiring_done >= 0.25 and (self.sensed_once or now - self.started > self.startup_wait)

    def publish_status(self, outcome: str = "", message: str = "", before: tuple[str, Any] | None = None) -> None:
        """Keep the session in memory, then announce it (``before``: a message that must go first)."""
        plan_id = self.plan.plan_id if self.plan else 0
        self.status = Status(self.phase, plan_id, self.next_index, self.replans, outcome, message)
        self.keep()  # before the announcement: a restart must resume from what others were told
        if before is not None:
            self.send(*before)
        self.send("/pelea/status", self.status)

    def request_plan(self, reason: str) -> None:
        self.phase = "planning"
        self.awaiting = None
        self.request_id += 1
        request = ReplanRequest(self.request_id, reason, snapshot_of(self.monitor.belief))
        self.publish_status(message=reason, before=("/pelea/replan_request", request))  # the planner first

    def replan(self, reason: str) -> None:
        self.replans += 1
        self.stalled += 1
        if self.stalled > self.max_replans:
            self.finish("gave-up", f"{self.max_replans} replans in a row without progress; last: {reason}")
            return
        self.get_logger().info(f"replanning: {reason}")
        self.request_plan(reason)

    def finish(self, outcome: str, message: str) -> None:
        self.phase = "finished"
        self.awaiting = None
        self.publish_status(outcome, message)
        self.get_logger().info(f"session finished: {outcome} ({message})")

    # -- plans and actions ---------------------------------------------------------------
    def on_plan(self, plan: Plan) -> None:
        if plan.request_id != self.request_id or self.phase != "planning":
            return  # an answer to an older request, or a re-delivered one
        if plan.status != "solved":
            self.plan = plan
            self.finish("no-plan", plan.message or plan.status)
            return
        self.plan = plan
        self.authorize(0)

    def authorize(self, index: int) -> None:
        assert self.plan is not None
        self.next_index = index
        if index >= len(self.plan.steps):
            if self.monitor.goals_hold():
                self.finish("goal-reached", f"all goals hold after {len(self.plan.steps)} step(s) of plan {self.plan.plan_id}")
            else:
                self.replan("the plan ended before the goals")
            return
        step = self.plan.steps[index]
        self.phase = "executing"
        self.awaiting = (dispatch_id(self.plan.plan_id, index), time.monotonic() + self.result_deadline)
        self.publish_status(message=f"next: {step.text()}")  # first: the robot should not wait for introspection
        predicted = self.monitor.predicted_after(step.name, step.args)
        if predicted is not None:
            self.send("/pelea/expected_state", ExpectedState(self.plan.plan_id, index, [list(f) for f in sorted(predicted.facts)]))

    def on_result(self, result: ActionResult) -> None:
        # A result may come twice (re-delivered after a restart, re-sent by the robot); a time-out
        # and the robot's late answer for the same dispatch are two different results.
        key = f"{result.dispatch_id}/{result.status}"
        if key in self.handled or self.phase == "finished":
            return
        self.handled.add(key)
        sensed = _facts(result.sensed)
        if sensed is not None:
            self.pending_events += self.monitor.new_events(sensed)
        differences: list[str] = []
        if result.status == "succeeded":
            differences = self.monitor.action_succeeded(result.step.name, result.step.args, sensed)
        elif sensed is not None:
            differences = self.monitor.sensed(sensed)
        if self.awaiting is None or result.dispatch_id != self.awaiting[0]:
            # A result that arrives after its time-out still changed the world.
            if self.phase == "planning" and self.pending_events:
                self.react_to_events(differences)
            elif self.phase == "planning" and result.status == "succeeded":
                self.request_plan(f"late result of {result.step.text()} changed the state")
            else:
                self.keep()
            return
        self.awaiting = None
        self.judge(result, differences)

    def judge(self, result: ActionResult, differences: list[str]) -> None:
        step = result.step
        if result.status == "rejected":  # it would fail the same way after any replan
            self.finish("rejected", f"{step.text()} cannot be performed: {result.message}")
            return
        if self.pending_events:
            self.react_to_events(differences)
            return
        if result.status != "succeeded":
            detail = f"; sensed {' '.join(differences)}" if differences else ""
            self.replan(f"{step.text()} {result.status}: {result.message}{detail}")
            return
        if not differences:  # the world is as predicted: the rest of a valid plan is still valid
            self.stalled = 0
            self.authorize(result.index + 1)
            return
        verdict = self.monitor.remaining_plan_holds([(s.name, s.args) for s in self.plan.steps[result.index + 1 :]])
        if verdict.keep_plan:
            self.authorize(result.index + 1)
        else:
            detail = f"; sensed {' '.join(differences)}" if differences else ""
            self.replan(f"mismatch after {step.text()}: {verdict.reason}{detail}")

    def react_to_events(self, differences: list[str]) -> None:
        """The paper's reaction to an exogenous event: no (can-continue), then a new plan."""
        events = sorted(set(self.pending_events))
        self.pending_events = []
        self.monitor.interrupt()
        detail = f"; sensed {' '.join(differences)}" if differences else ""
        self.replan(f"exogenous event {' '.join(atom_text(e) for e in events)}: (can-continue) removed{detail}")

    def on_state(self, snapshot: StateSnapshot) -> None:
        sensed = _facts(snapshot)
        self.sensed_once = True
        self.pending_events += self.monitor.new_events(sensed)
        if self.awaiting is not None:
            return  # the action's own result brings the sensed state it left behind
        self.monitor.sensed(sensed)
        if self.pending_events and self.phase == "planning":
            self.react_to_events([])


def main() -> None:
    run_node(Monitoring)


if __name__ == "__main__":
    main()
