"""Monitoring's decisions, driven without DDS: plans in, authorizations out, every cross-check direct.

The rehabilitation use case is compiled and planned for real (decision support's
planner); the robot is played by applying each authorized step to a true world.
"""

from __future__ import annotations

import pytest

from pelea_py.core.belief import Belief
from pelea_py.core.monitoring import Limits, MonitoringDecisions, Phase
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import ActionResult, Plan, ReplanRequest, StateSnapshot, Status, Step, snapshot_of, state_of
from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.planners.chain import PlannerChain


class Rig:
    """Monitoring's decisions, decision support's planner and a true world, wired by hand."""

    def __init__(self, out, limits: Limits = Limits()) -> None:
        self.task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
        self.info = UseCaseInfo.load(out / "usecase.yaml")
        self.planner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
        self.refused: list[str] = []
        self.decisions = MonitoringDecisions(Belief(self.task, self.info), limits, refuse=self.refused.append)
        self.world = self.task.initial_state()
        self.now = 0.0
        self.sent: list[Outgoing] = []

    def take(self, out: list[Outgoing]) -> list[Outgoing]:
        self.sent += out
        return out

    def last(self, topic: str):
        return next(m.payload for m in reversed(self.sent) if m.topic == topic)

    def answer(self, request: ReplanRequest) -> list[Outgoing]:
        steps = self.planner.plan(state_of(request.state)).steps
        plan = Plan(request.request_id, request.request_id, "solved", list(steps), "kairos", 0.0)
        return self.take(self.decisions.on_plan(plan, self.now))

    def sensed(self) -> StateSnapshot:
        return StateSnapshot([list(f) for f in sorted(self.world.facts) if self.info.is_sensed(f[0])])

    def perform(self, status: Status, outcome: str = "succeeded") -> list[Outgoing]:
        """The robot does the authorized step (or fails it) and reports what it senses."""
        plan = self.decisions.plan
        step = plan.steps[status.next_index]
        if outcome == "succeeded":
            self.world = self.task.apply(self.world, step.name, step.args)
        self.now += 1.0
        result = ActionResult(f"{plan.plan_id}:{status.next_index}", plan.plan_id, status.next_index, step, outcome,
                              "", self.sensed())
        return self.take(self.decisions.on_result(result, self.now))

    def run_to_the_end(self, limit: int = 60) -> Status:
        status = self.last("/pelea/status")
        for _ in range(limit):
            if status.phase == "finished":
                return status
            if status.phase == "planning":
                self.answer(self.last("/pelea/replan_request"))
            else:
                self.perform(status)
            status = self.last("/pelea/status")
        raise AssertionError("the session did not finish")


@pytest.fixture()
def rig(compiled_dir):
    return Rig(compiled_dir("rehabilitation", "numeric"))


def _started(rig: Rig) -> Rig:
    rig.take(rig.decisions.on_state(rig.sensed(), rig.now))
    out = rig.take(rig.decisions.start(rig.now))
    assert [m.topic for m in out] == ["/pelea/replan_request", "/pelea/status"]  # the planner first
    assert rig.decisions.phase is Phase.PLANNING
    return rig


def test_the_nominal_session_authorizes_each_step_in_turn_and_reaches_the_goal(rig):
    _started(rig)
    out = rig.answer(rig.last("/pelea/replan_request"))
    assert out[0].payload == Status("executing", 1, 0, 0, "", "next: (detect-patient nao p1)")
    assert out[1].topic == "/pelea/expected_state" and out[1].body().index == 0  # made once the status is out
    final = rig.run_to_the_end()
    assert (final.outcome, final.replans) == ("goal-reached", 0)
    assert len([m for m in rig.sent if m.topic == "/pelea/status" and m.payload.phase == "executing"]) == 15


def test_a_result_for_a_dispatch_never_authorized_or_with_another_step_is_refused(rig):
    _started(rig)
    rig.answer(rig.last("/pelea/replan_request"))
    before = rig.decisions.memory()
    future = ActionResult("1:14", 1, 14, Step("finish-exercise", ["nao", "p1", "s1", "e1"]), "succeeded")
    swapped = ActionResult("1:0", 1, 0, Step("say", ["please leave the room"]), "succeeded")
    assert rig.decisions.on_result(future, 1.0) == [] and rig.decisions.on_result(swapped, 1.0) == []
    assert len(rig.refused) == 2 and "never authorized" in rig.refused[0]
    assert rig.decisions.memory() == before  # the belief and the session untouched


def test_a_plan_for_another_request_or_after_the_answer_is_ignored(rig):
    _started(rig)
    stranger = Plan(10**9, 10**9, "solved", [Step("say", ["hello"])], "forged", 0.0)
    assert rig.decisions.on_plan(stranger, 0.0) == []
    rig.answer(rig.last("/pelea/replan_request"))
    again = Plan(1, 1, "solved", [Step("say", ["hello"])], "forged", 0.0)
    assert rig.decisions.on_plan(again, 0.0) == []  # executing: the plan is not replaced
    assert rig.decisions.plan.steps[0].name == "detect-patient"


def _six_steps_in(rig: Rig) -> Rig:
    """The session planned and its first six steps performed: the exercise island has begun."""
    rig.answer(rig.last("/pelea/replan_request"))
    for _ in range(6):
        rig.perform(rig.last("/pelea/status"))
    return rig


def test_the_patient_leaving_interrupts_the_nominal_flow_and_the_new_plan_recovers(rig):
    _six_steps_in(_started(rig))
    rig.world = rig.info.apply_event(rig.world, "patient-left", ["p1"])
    rig.perform(rig.last("/pelea/status"))
    status = rig.last("/pelea/status")
    assert status.phase == "planning" and status.message.startswith(
        "exogenous event (patient-left p1): the nominal flow is interrupted (can-continue removed)")
    assert ("can-continue",) not in state_of(rig.last("/pelea/replan_request").state).facts
    recovery = rig.answer(rig.last("/pelea/replan_request"))
    assert recovery[0].payload.plan_id == 2
    assert rig.run_to_the_end().outcome == "goal-reached"
    assert any(s.name.startswith("restore-island") for s in rig.decisions.plan.steps)


def test_an_event_sensed_while_an_action_is_in_flight_stops_it_and_the_recovery_is_planned_at_once(compiled_dir):
    rig = _six_steps_in(_started(Rig(compiled_dir("rehabilitation", "numeric"), Limits(stop_on_event=True))))
    in_flight = rig.last("/pelea/status")
    assert in_flight.phase == "executing"
    rig.world = rig.info.apply_event(rig.world, "patient-left", ["p1"])
    out = rig.take(rig.decisions.on_state(rig.sensed(), rig.now))  # the sensors, before any result
    assert [m.topic for m in out] == ["/pelea/replan_request", "/pelea/status"]
    status = rig.last("/pelea/status")
    assert status.phase == "planning" and "during (correct-pose nao e1 p1), which is stopped" in status.message
    assert rig.decisions.awaiting is None  # no longer waiting: the robot cancels the step
    late = ActionResult(f"1:{in_flight.next_index}", 1, in_flight.next_index, rig.decisions.plan.steps[in_flight.next_index],
                        "failed", "abandoned", rig.sensed())
    assert rig.decisions.on_result(late, rig.now) == []  # its abandonment changes nothing
    rig.answer(rig.last("/pelea/replan_request"))
    assert rig.decisions.plan.steps[0].name == "search-patient"
    assert rig.run_to_the_end().outcome == "goal-reached"


def test_without_stop_on_event_the_action_in_flight_ends_first_and_its_result_brings_the_event(rig):
    _six_steps_in(_started(rig))
    rig.world = rig.info.apply_event(rig.world, "patient-left", ["p1"])
    assert rig.decisions.on_state(rig.sensed(), rig.now) == []  # the simulated robot's step goes on
    rig.perform(rig.last("/pelea/status"))
    assert rig.last("/pelea/status").message.startswith("exogenous event (patient-left p1): the nominal flow")


def test_a_failed_action_is_replanned_with_its_reason_until_the_limit(compiled_dir):
    rig = _started(Rig(compiled_dir("rehabilitation", "numeric"), Limits(max_replans=2)))
    for _ in range(3):
        rig.answer(rig.last("/pelea/replan_request"))
        rig.perform(rig.last("/pelea/status"), outcome="failed")
    status = rig.last("/pelea/status")
    assert (status.phase, status.outcome) == ("finished", "gave-up")
    assert "2 replans in a row without progress; last: (detect-patient nao p1) failed" in status.message


def test_a_rejected_action_ends_the_session(rig):
    _started(rig)
    rig.answer(rig.last("/pelea/replan_request"))
    rig.perform(rig.last("/pelea/status"), outcome="rejected")
    assert rig.last("/pelea/status").outcome == "rejected"


def test_no_result_by_the_deadline_is_a_time_out_and_a_replan(compiled_dir):
    rig = _started(Rig(compiled_dir("rehabilitation", "numeric"), Limits(result_deadline=5.0)))
    rig.answer(rig.last("/pelea/replan_request"))
    assert all(m.again for m in rig.decisions.on_timer(4.0))  # only a re-announcement before the deadline
    out = rig.decisions.on_timer(5.5)
    assert out[-1].payload.message == "no action result arrived" and rig.decisions.phase is Phase.PLANNING


def test_a_silent_session_announces_its_status_again_and_its_pending_request(rig):
    _started(rig)
    assert rig.decisions.on_timer(0.5) == []  # announced half a second ago: nothing yet
    again = rig.decisions.on_timer(1.5)
    assert [(m.topic, m.again) for m in again] == [("/pelea/replan_request", True), ("/pelea/status", True)]
    assert again[0].payload == rig.last("/pelea/replan_request")  # the same request, its plan sent again
    assert rig.decisions.on_timer(1.6) == []  # once per period
    rig.decisions.finish("goal-reached", "test")
    assert rig.decisions.on_timer(10.0) == []  # a finished session says nothing more


def test_the_memory_changes_kept_at_each_announcement_add_up_to_the_whole_memory(rig):
    _started(rig)
    kept = rig.decisions.memory_changes()
    lines = []
    status = rig.answer(rig.last("/pelea/replan_request"))[0].payload
    for _ in range(6):  # a few actions: each line holds what it changed, not the session so far
        lines.append(rig.decisions.memory_changes())
        kept.update(lines[-1])
        status = rig.perform(status)[0].payload
    kept.update(rig.decisions.memory_changes())
    assert kept == rig.decisions.memory()
    assert "plan" in lines[0] and all("plan" not in line for line in lines[1:])  # the plan when it is new
    assert all(sum(name.startswith("authorized ") for name in line) == 1 for line in lines[1:])


def test_memory_resumes_the_session_where_it_was(compiled_dir, rig):
    _started(rig)
    rig.answer(rig.last("/pelea/replan_request"))
    rig.perform(rig.last("/pelea/status"))
    memory = rig.decisions.memory()
    restarted = Rig(compiled_dir("rehabilitation", "numeric"))
    out = restarted.decisions.resume(memory, 100.0)
    assert [m.payload for m in out] == [rig.last("/pelea/status")]
    assert restarted.decisions.memory() == memory
    assert restarted.decisions.awaiting[0] == "1:1"
    planning = Rig(compiled_dir("rehabilitation", "numeric"))
    _started(planning)
    out = Rig(compiled_dir("rehabilitation", "numeric")).decisions.resume(planning.decisions.memory(), 0.0)
    assert [m.topic for m in out] == ["/pelea/status", "/pelea/replan_request"]
    assert snapshot_of(state_of(out[1].payload.state)) == planning.last("/pelea/replan_request").state
