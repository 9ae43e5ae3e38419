"""Execution's decisions, driven without DDS: monitoring's status in, dispatches and time-outs out."""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.execution import ExecutionDecisions
from pelea_py.core.payloads import ActionResult, Plan, Status, Step

STEPS = [Step("greet", ["nao", "p1"]), Step("wave", ["nao"])]
PLAN = Plan(1, 1, "solved", STEPS, "kairos", 0.001)


def _executing(index: int, plan_id: int = 1) -> Status:
    return Status("executing", plan_id, index, 0)


def _result(index: int, status: str = "succeeded", plan_id: int = 1) -> ActionResult:
    return ActionResult(f"{plan_id}:{index}", plan_id, index, STEPS[index], status)


def test_the_authorized_step_is_dispatched_once_whichever_comes_first():
    plan_first, status_first = ExecutionDecisions(10.0), ExecutionDecisions(10.0)
    assert plan_first.on_plan(PLAN, 0.0) == []  # no status yet: nothing is authorized
    (dispatch,) = plan_first.on_status(_executing(0), 0.0)
    assert status_first.on_status(_executing(0), 0.0) == []  # the plan is not here yet
    assert status_first.on_plan(PLAN, 0.0) == [dispatch]
    assert dispatch.topic == topics.ACTION_DISPATCH and dispatch.payload.dispatch_id == "1:0"
    assert dispatch.payload.step == STEPS[0] and not dispatch.again
    assert plan_first.on_plan(PLAN, 1.0) == []  # the same plan again: nothing new to do


def test_one_action_at_a_time_and_the_next_once_the_result_is_in():
    decisions = ExecutionDecisions(10.0)
    decisions.on_plan(PLAN, 0.0)
    decisions.on_status(_executing(0), 0.0)
    assert decisions.on_status(_executing(1), 0.5) == []  # an authorization overtook the result: it waits
    (dispatch,) = decisions.on_result(_result(0), 1.0)
    assert dispatch.payload.dispatch_id == "1:1"


def test_a_repeated_status_sends_the_action_in_flight_again_or_its_result():
    decisions = ExecutionDecisions(10.0)
    decisions.on_plan(PLAN, 0.0)
    (first,) = decisions.on_status(_executing(0), 0.0)
    (again,) = decisions.on_status(_executing(0), 1.0)
    assert again.again and again.payload == first.payload  # same dispatch id: the robot does it once
    result = _result(0)
    decisions.on_result(result, 2.0)
    (answer,) = decisions.on_status(_executing(0), 3.0)
    assert answer.topic == topics.ACTION_RESULT and answer.again and answer.payload == result


def test_a_result_of_a_dispatch_it_never_sent_is_ignored():
    decisions = ExecutionDecisions(10.0)
    decisions.on_plan(PLAN, 0.0)
    decisions.on_status(_executing(0), 0.0)
    assert decisions.on_result(_result(1), 1.0) == []
    assert decisions.in_flight is not None


def test_an_action_without_result_times_out_once():
    told: list[str] = []
    decisions = ExecutionDecisions(5.0, log=told.append)
    decisions.on_plan(PLAN, 0.0)
    decisions.on_status(_executing(0), 100.0)
    assert decisions.on_timer(104.9) == []
    (timeout,) = decisions.on_timer(105.0)
    assert timeout.topic == topics.ACTION_RESULT
    assert (timeout.payload.dispatch_id, timeout.payload.status) == ("1:0", "timeout")
    assert timeout.payload.message == "no result within 5 s" and told == ["(greet nao p1) timed out after 5 s"]
    assert decisions.on_timer(200.0) == []


def test_nothing_is_dispatched_unless_the_session_executes():
    decisions = ExecutionDecisions(10.0)
    decisions.on_plan(PLAN, 0.0)
    for phase in ("starting", "planning", "finished"):
        assert decisions.on_status(Status(phase, 1, 0, 0), 0.0) == []
    assert decisions.on_status(_executing(2), 0.0) == []  # past the plan's end
    assert decisions.on_status(_executing(0, plan_id=7), 0.0) == []  # a plan it does not have
