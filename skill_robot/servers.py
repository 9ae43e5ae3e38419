"""The skill robot's ROS 2 side: one action server per skill (``/skill/<name>``) and two sensor topics.

Each goal runs for its duration, sending feedback, and ends succeeded, aborted
(``error_code`` 1 and the reason in ``error_msg``), or canceled when its client
cancels it. ``/humans/persons/tracked`` (``pelea_skills/msg/IdsList``) lists the
tracked persons and ``/humans/placements`` (``pelea_skills/msg/Placements``) who is
in which zone, ten times a second; with blocks on its table, ``/scene/table``
(``pelea_skills/msg/TableScene``) what rests where and what is free, as often. What happens is printed, one line each.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from typing import Any

import rclpy
from pelea_skills.action import LookAt, LookForHuman, Manipulate, NavigateTo, PlayMotion, Say
from pelea_skills.msg import IdsList, Placement, Placements, TableScene
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node

from skill_robot.world import World

TYPES = {"say": Say, "navigate_to": NavigateTo, "look_at": LookAt, "look_for_human": LookForHuman,
         "play_motion": PlayMotion, "manipulate": Manipulate}
STEP = 0.02  # seconds between a running goal's looks at the clock and at a cancel request


def say(line: str) -> None:
    """One line of what happened, after the wall-clock time it happened at (for benchmarks and tests)."""
    print(f"{time.time():.6f} {line}", flush=True)


def _fields(message: Any) -> dict[str, Any]:
    return {name: getattr(message, name) for name in message.get_fields_and_field_types()}


class SkillRobot(Node):
    def __init__(self, world: World) -> None:
        super().__init__("skill_robot", namespace=f"/{world.namespace}" if world.namespace else "/")
        self.world = world
        root = self.root = f"/{world.namespace}" if world.namespace else ""
        self.lock = threading.Lock()
        group = ReentrantCallbackGroup()
        self.servers = [
            ActionServer(self, kind, f"{root}/skill/{skill}", self._executor_for(skill, kind),
                         goal_callback=self._acceptor_for(skill),
                         cancel_callback=lambda _goal: CancelResponse.ACCEPT, callback_group=group)
            for skill, kind in TYPES.items()]
        self.tracked = self.create_publisher(IdsList, f"{root}/humans/persons/tracked", 10)
        self.placements = self.create_publisher(Placements, f"{root}/humans/placements", 10)
        self.table = self.create_publisher(TableScene, f"{root}/scene/table", 10) if world.blocks else None
        self.create_timer(0.1, self.publish_sensors, callback_group=group)

    def _acceptor_for(self, skill: str):
        def accept(request: Any) -> GoalResponse:
            say(f"accepted {self.root}/skill/{skill}: {_fields(request)}")
            return GoalResponse.ACCEPT
        return accept

    def _executor_for(self, skill: str, kind: Any):
        def execute(goal: Any) -> Any:
            return self.run(skill, kind, goal)
        return execute

    def run(self, skill: str, kind: Any, goal: Any) -> Any:
        request = _fields(goal.request)
        with self.lock:
            number, said = self.world.start(skill, time.monotonic())
        say(f"goal {self.root}/skill/{skill} #{number}: {request}")
        for line in said:
            say(line)
        self.publish_sensors()
        hang = (skill, number) in self.world.script.hang
        duration = self.world.script.duration_of(skill)
        started = time.monotonic()
        while hang or time.monotonic() - started < duration:
            if goal.is_cancel_requested:
                goal.canceled()
                say(f"canceled {self.root}/skill/{skill} #{number}")
                return self._result(kind, 1, "canceled")
            if not rclpy.ok():
                goal.abort()
                return self._result(kind, 1, "the robot is shutting down")
            goal.publish_feedback(self._feedback(kind, min(1.0, (time.monotonic() - started) / max(duration, 1e-6))))
            time.sleep(STEP)
        with self.lock:
            ok, why = self.world.finish(skill, number, request)
        self.publish_sensors()
        if ok:
            goal.succeed()
            say(f"succeeded {self.root}/skill/{skill} #{number}")
            return self._result(kind, 0, "")
        goal.abort()
        say(f"aborted {self.root}/skill/{skill} #{number}: {why}")
        return self._result(kind, 1, why)

    @staticmethod
    def _result(kind: Any, code: int, why: str) -> Any:
        result = kind.Result()
        result.error_code = code
        result.error_msg = why
        return result

    @staticmethod
    def _feedback(kind: Any, done: float) -> Any:
        feedback = kind.Feedback()
        if hasattr(feedback, "progress"):
            feedback.progress = float(done)
        elif hasattr(feedback, "distance_remaining"):
            feedback.distance_remaining = float(3.0 * (1.0 - done))
        return feedback

    def publish_sensors(self) -> None:
        with self.lock:
            for line in self.world.tick(time.monotonic()):
                say(line)
            tracked = sorted(self.world.tracked)
            where = self.world.placements()
            scene = self.world.scene() if self.table is not None else None
        stamp = self.get_clock().now().to_msg()
        ids = IdsList(ids=tracked)
        ids.header.stamp = stamp
        self.tracked.publish(ids)
        placements = Placements(placements=[Placement(id=who, zone=zone) for who, zone in where])
        placements.header.stamp = stamp
        self.placements.publish(placements)
        if self.table is not None and scene is not None:
            table = TableScene(on_table=scene["on_table"], clear=scene["clear"], free_hands=scene["free_hands"],
                               stacked=[Placement(id=b, zone=u) for b, u in scene["stacked"]],
                               held=[Placement(id=b, zone=h) for b, h in scene["held"]])
            table.header.stamp = stamp
            self.table.publish(table)


def _stop(*_: Any) -> None:
    """SIGTERM: shut ROS down; a robot that is still there 3 s later ends anyway (once, in a bench's tenth
    session, the executor's shutdown never returned and the robot outlived its SIGTERM)."""
    last_resort = threading.Timer(3.0, lambda: os._exit(0))
    last_resort.daemon = True
    last_resort.start()
    rclpy.try_shutdown()


def serve(world: World) -> None:
    rclpy.init()
    signal.signal(signal.SIGTERM, _stop)
    node = SkillRobot(world)
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    say(f"skill robot {world.robot} ready in {world.robot_zone}: {node.root}/skill/{{{','.join(TYPES)}}}")
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
