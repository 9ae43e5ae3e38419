"""The robot's side of the protocol and the translators, driven without DDS.

The robot is the real simulated driver over the compiled rehabilitation task;
the catalogues are the scenario's own.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pelea_py.core import topics
from pelea_py.core.catalogue import HighToLow, LowToHigh
from pelea_py.core.payloads import ActionDispatch, Plan, RobotCommand, RobotEvent, RobotFeedback, Status
from pelea_py.core.robot_protocol import ABANDONED, RobotProtocol, performed_in
from pelea_py.core.task import Task
from pelea_py.core.translation import HighToLowDecisions, LowToHighDecisions
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.planners.chain import PlannerChain
from sim_robot.driver import SimulatedDriver

CATALOGUES = Path(__file__).resolve().parent.parent / "catalogues" / "rehabilitation"


class Robot:
    """A simulated robot behind the protocol, with highToLow to make its commands."""

    def __init__(self, out: Path, **settings) -> None:
        self.task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
        self.info = UseCaseInfo.load(out / "usecase.yaml")
        self.plan = Plan(1, 1, "solved", list(PlannerChain(out / "domain.pddl", out / "problem.pddl")
                                              .plan(self.task.initial_state()).steps), "kairos", 0.0)
        self.refused: list[str] = []
        self.driver = SimulatedDriver(self.task, self.info, LowToHigh(CATALOGUES / "low_to_high.yaml"), **settings)
        self.protocol = RobotProtocol(self.driver, refuse=self.refused.append)
        self.high_to_low = HighToLowDecisions(HighToLow(CATALOGUES / "high_to_low.yaml", self.info))
        self.protocol.on_plan(self.plan, 0.0)

    def command(self, index: int) -> RobotCommand:
        step = self.plan.steps[index]
        (out,) = self.high_to_low.on_dispatch(ActionDispatch(f"1:{index}", 1, index, step))
        return out.payload

    def authorize(self, index: int, now: float = 0.0):
        return self.protocol.on_status(Status("executing", 1, index, 0), now)


@pytest.fixture()
def robot(compiled_dir):
    return Robot(compiled_dir("rehabilitation"), duration=0.1)


def _feedback(out) -> RobotFeedback:
    (message,) = [m for m in out if m.topic == topics.ROBOT_FEEDBACK]
    return message.payload


def test_an_authorized_command_is_performed_once_after_its_duration(robot):
    robot.authorize(0)
    command = robot.command(0)
    assert len(command.commands) == 2  # look-around, track-person: 0.2 s
    assert robot.protocol.on_command(command, 10.0) == []
    assert robot.protocol.on_timer(10.19) == []
    feedback = _feedback(robot.protocol.on_timer(10.2))
    assert (feedback.dispatch_id, feedback.status) == ("1:0", "succeeded")
    assert ("detected-patient", "nao", "p1") in robot.driver.world.facts
    memory = robot.protocol.memory_changes()
    assert performed_in(memory) == [("1:0", robot.plan.steps[0])] and "world" in memory
    again = _feedback(robot.protocol.on_command(command, 11.0))  # sent again upstream: answered, not redone
    assert again == feedback and robot.protocol.memory_changes() is None


def test_a_command_waits_for_its_authorization_and_one_never_authorized_is_refused(robot):
    robot.authorize(0)
    early = robot.command(1)
    assert robot.protocol.on_command(early, 0.0) == [] and "1:1" in robot.protocol.held  # its status is on its way
    robot.protocol.on_command(robot.command(0), 0.0)
    robot.protocol.on_timer(1.0)
    robot.authorize(1, 1.0)
    assert "1:1" not in robot.protocol.held and [c.dispatch_id for c in robot.protocol.queue] == ["1:1"]
    robot.protocol.on_timer(2.0)
    robot.authorize(3, 2.0)
    behind = robot.command(2)  # behind the authorized step, never performed: refused at once
    assert robot.protocol.on_command(behind, 2.0) == [] and "1:2" not in robot.protocol.held
    assert len(robot.refused) == 1 and "1:2" in robot.refused[0]
    forged = RobotCommand("1:3", robot.plan.steps[0], robot.command(0).commands)  # the authorized id, another step
    robot.protocol.on_command(forged, 2.0)
    assert len(robot.refused) == 2 and not robot.protocol.queue and "1:3" not in robot.protocol.completed
    robot.protocol.on_command(robot.command(4), 2.0)  # ahead: held
    robot.protocol.on_status(Status("finished", 1, 3, 0, "gave-up"), 3.0)  # the session ends: refused too
    assert not robot.protocol.held and len(robot.refused) == 3


def test_a_command_monitoring_stopped_waiting_for_is_abandoned_without_its_effects(robot):
    robot.authorize(0)
    robot.protocol.on_command(robot.command(0), 0.0)
    robot.protocol.on_timer(0.05)
    out = robot.protocol.on_status(Status("planning", 1, 0, 1), 0.1)  # its time ran out: a replan
    feedback = _feedback(out)
    assert (feedback.status, feedback.message) == ("failed", ABANDONED)
    assert ("detected-patient", "nao", "p1") not in robot.driver.world.facts


def test_bookkeeping_is_acknowledged_at_once_and_scripted_failures_happen_once(compiled_dir):
    robot = Robot(compiled_dir("rehabilitation"), duration=0.1, fail_once="detect-patient")
    robot.authorize(0)
    robot.protocol.on_command(robot.command(0), 0.0)
    assert _feedback(robot.protocol.on_timer(1.0)).message == "commanded failure (fail_once)"
    bookkeeping = RobotCommand("1:0", robot.plan.steps[0], [])  # no commands: the robot has nothing to do
    robot.protocol.completed.clear()
    feedback = _feedback(robot.protocol.on_command(bookkeeping, 2.0))  # done at once, at its own authorization
    assert (feedback.status, feedback.message) == ("succeeded", "bookkeeping: no robot command")


def test_a_restarted_robot_remembers_what_it_did_and_its_world(compiled_dir, robot):
    robot.authorize(0)
    robot.protocol.on_command(robot.command(0), 0.0)
    robot.protocol.on_timer(1.0)
    memory = robot.protocol.memory_changes()
    restarted = Robot(compiled_dir("rehabilitation"))
    assert restarted.protocol.resume(memory) == 1
    assert restarted.driver.world == robot.driver.world
    assert _feedback(restarted.protocol.on_command(robot.command(0), 0.0)).status == "succeeded"  # not redone


def test_an_event_changes_the_world_and_is_sensed_at_once(robot):
    (sensors,) = robot.protocol.on_event(RobotEvent("patient-left", ["p1"]))
    assert sensors.topic == topics.ROBOT_SENSORS
    assert any(r.reading == "person-tracker/left-zone" for r in sensors.payload.readings)
    assert "world" in robot.protocol.memory_changes()
    with pytest.raises(ValueError, match="not an object of the running problem"):
        robot.protocol.on_event(RobotEvent("patient-left", ["nobody"]))


def test_lowtohigh_turns_feedback_into_a_result_with_the_sensed_state(robot):
    robot.authorize(0)
    robot.protocol.on_command(robot.command(0), 0.0)
    feedback = _feedback(robot.protocol.on_timer(1.0))
    low_to_high = LowToHighDecisions(LowToHigh(CATALOGUES / "low_to_high.yaml"))
    (result,) = low_to_high.on_feedback(feedback)
    assert result.topic == topics.ACTION_RESULT and not result.again
    assert (result.payload.plan_id, result.payload.index, result.payload.status) == (1, 0, "succeeded")
    assert ["detected-patient", "nao", "p1"] in result.payload.sensed.facts
    assert low_to_high.on_feedback(feedback)[0].again  # the same dispatch reported twice is marked so


def test_hightolow_rejects_a_step_its_catalogue_cannot_translate(robot, tmp_path):
    catalogue = tmp_path / "high_to_low.yaml"
    catalogue.write_text("format: 1\ndomain: rehabilitation\ndefault: none\nactions: {}\n")
    told: list[str] = []
    decisions = HighToLowDecisions(HighToLow(catalogue), log=told.append)  # checked against no use case
    (out,) = decisions.on_dispatch(ActionDispatch("1:0", 1, 0, robot.plan.steps[0]))
    assert out.topic == topics.ACTION_RESULT and out.payload.status == "rejected" and told
