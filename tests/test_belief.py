"""Beliefing's state comparison on the rehabilitation use case, without ROS."""

from __future__ import annotations

import pytest

from pelea_py.core.belief import Belief, describe_differences
from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.planners.up_engines import solve


@pytest.fixture()
def session(compiled_dir):
    out = compiled_dir("rehabilitation", "numeric")
    task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
    belief = Belief(task, UseCaseInfo.load(out / "usecase.yaml"))
    steps = list(solve(task.problem).steps)
    return belief, steps


def _sensed_after(belief: Belief, name, args):
    return belief.sensed_part(belief.task.apply(belief.state, name, args).facts)


def test_an_action_that_went_as_predicted_keeps_the_plan(session):
    belief, steps = session
    name, args = steps[0]
    assert belief.action_succeeded(name, args, _sensed_after(belief, name, args)) == []
    assert belief.remaining_plan_holds(steps[1:]).keep_plan


def test_sensed_facts_replace_the_prediction_but_internal_facts_stay(session):
    belief, steps = session
    for name, args in steps[:3]:
        belief.action_succeeded(name, args, _sensed_after(belief, name, args))
    assert ("greeted-patient", "nao", "p1") in belief.state.facts
    belief.sensed({("at-training-area", "nao", "gym")})  # the tracker lost the patient
    assert ("detected-patient", "nao", "p1") not in belief.state.facts
    assert ("greeted-patient", "nao", "p1") in belief.state.facts  # internal: not the sensors' to say
    verdict = belief.remaining_plan_holds(steps[3:])
    assert not verdict.keep_plan and "would no longer apply" in verdict.reason


def test_the_patient_leaving_is_an_event_that_stops_the_nominal_flow(session):
    belief, steps = session
    for name, args in steps[:6]:
        belief.action_succeeded(name, args, _sensed_after(belief, name, args))
    name, args = steps[6]
    left = ((_sensed_after(belief, name, args) - {("at-training-area", "p1", "gym"), ("detected-patient", "nao", "p1")})
            | {("patient-left", "p1")})
    assert belief.new_events(left) == [("patient-left", "p1")]
    differences = belief.action_succeeded(name, args, left)
    assert differences == ["+(patient-left p1)", "-(at-training-area p1 gym)", "-(detected-patient nao p1)"]
    belief.interrupt()
    assert ("can-continue",) not in belief.state.facts
    assert not belief.remaining_plan_holds(steps[7:]).keep_plan
    assert belief.new_events(left) == []  # now believed: not reported twice


def test_a_sensed_difference_the_plan_does_not_need_is_tolerated(session):
    belief, steps = session
    name, args = steps[0]
    extra = _sensed_after(belief, name, args) | {("at-training-area", "p1", "gym")}
    assert belief.action_succeeded(name, args, extra) == ["+(at-training-area p1 gym)"]
    assert belief.remaining_plan_holds(steps[1:]).keep_plan


def test_an_action_the_belief_does_not_allow_is_a_mismatch(session):
    belief, steps = session
    name, args = steps[2]  # greet-patient before detection
    assert "not applicable" in belief.action_succeeded(name, args, None)[0]


def test_differences_are_listed_added_then_removed():
    assert describe_differences({("a",), ("b",)}, {("b",), ("c",)}) == ["+(c)", "-(a)"]
