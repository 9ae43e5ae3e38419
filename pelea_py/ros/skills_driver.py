"""The ``ros`` robot driver: each command a ROS 2 action goal or a topic message, as the robot catalogue says.

It is what connects pelea to a robot that speaks ROS 2 and nothing else (nav2,
a TIAGo's text-to-speech, ROS4HRI skills, naoqi_driver2's topics). For the step in
flight it sends the commands in order: an action goal (``send_goal_async``), whose
feedback is logged as progress and whose result — the server's status, then the
catalogue's ``succeeded`` rule and ``reason`` field — ends the command; or a
message on a topic, ended at once, after a fixed time, or by the next message on
a done topic. When monitoring stops waiting (an event mid-action, a time-out, a
replan, the end of the session) the protocol cancels the step, and the goal in
flight is cancelled on its server. Its readings come from the typed sensor topics
through the catalogue's rules; a change is published at once (``changed``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.node import Node

from pelea_py.core.payloads import Outcome, Reading, RobotCommand, RobotEvent
from pelea_py.core.robot_catalogue import Binding, RobotCatalogue, lookup
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.ros.interface_types import fill, import_type, load_checked, plain
from pelea_py.ros.node_log import NodeLog

#: Seconds between two progress lines of one goal: a server sends feedback at tens of hertz.
PROGRESS_EVERY = 1.0

STATUS_WORDS = {GoalStatus.STATUS_ABORTED: "aborted", GoalStatus.STATUS_CANCELED: "canceled",
                GoalStatus.STATUS_SUCCEEDED: "succeeded", GoalStatus.STATUS_UNKNOWN: "ended in an unknown state"}


@dataclass
class _Run:
    """One step in flight: which of its commands, the goal on its server, and how it ended."""

    command: RobotCommand
    index: int = -1
    goal: Any = None  # the goal handle of the action in flight
    wait_until: float | None = None  # a topic command done after a fixed time
    waiting_done: str = ""  # a topic command done by the next message on this topic
    server: str = ""  # the action server (or topic) of the command in flight
    outcome: Outcome | None = None
    said: list[str] = field(default_factory=list)


class RosSkillsDriver:
    def __init__(self, node: Node, catalogue: RobotCatalogue, info: UseCaseInfo, *, server_wait: float = 10.0,
                 changed: Callable[[], None] = lambda: None) -> None:
        self.node = node
        # rclpy's own logger finds its caller in every loaded module, even for a throttled line (1.7 ms a
        # call): at every feedback message of a 50 Hz server that was CPU the session's hops wanted.
        own = getattr(node, "log", None)
        self.log = own if isinstance(own, NodeLog) else NodeLog(node.get_logger().name)
        self.last_progress: dict[str, float] = {}  # server -> when the progress line of its goal was written
        self.catalogue = catalogue
        self.info = info
        self.changed = changed
        self.run: _Run | None = None
        self.clients: dict[str, ActionClient] = {}
        self.publishers: dict[str, Any] = {}
        self.types: dict[str, str] = {}  # each server's or topic's name -> its type
        self.latest: dict[str, dict] = {}  # sensor topic -> its last message, as plain data
        # gone: each rule's items ever listed
        self.seen: dict[int, set[str]] = {number: set() for number in range(len(catalogue.sensors))}
        self.last_readings: list[Reading] = []
        self.said_waiting = False
        for binding in catalogue.bindings.values():
            self._connect(binding)
        # One subscription per topic, whatever the number of its rules: a message changes all their
        # readings at once (two subscriptions would show a person both gone and still tracked).
        for topic, type_name in dict.fromkeys((rule.topic, rule.type) for rule in catalogue.sensors):
            node.create_subscription(import_type(type_name), topic, self._sensor_callback(topic), 10)
        self._wait_for_peers(server_wait)

    @classmethod
    def from_settings(cls, setting: Callable[[str], Any], node: Node, changed: Callable[[], None]) -> RosSkillsDriver:
        path = setting("robot_catalogue")
        if not path:
            raise ValueError("the ros driver needs a robot catalogue: pelea run --robot FILE (see docs/robots.md)")
        usecase = setting("usecase")
        return cls(node, load_checked(path), UseCaseInfo.load(usecase) if usecase else UseCaseInfo.plain("pddl"),
                   server_wait=float(setting("server_wait")), changed=changed)

    # -- start-up ----------------------------------------------------------------------------
    def _connect(self, binding: Binding) -> None:
        """The binding's action client or publisher; one per robot when each robot has its own."""
        kind = import_type(binding.type)
        for name in [binding.name_for(r) for r in self.catalogue.robots] if binding.per_robot else [binding.name]:
            self.types[name] = binding.type
            if binding.kind == "action" and name not in self.clients:
                self.clients[name] = ActionClient(self.node, kind, name)
            elif binding.kind == "topic" and name not in self.publishers:
                self.publishers[name] = self.node.create_publisher(kind, name, 10)
        if binding.done.get("topic"):
            topic = binding.done["topic"]
            self.node.create_subscription(import_type(binding.done["type"]), topic, self._done_callback(topic), 10)

    def _wait_for_peers(self, limit: float) -> None:
        """Every action server and every topic's other end is there within ``limit`` seconds, or one line
        naming each one missing (never a session that hangs on a server nobody started)."""
        deadline = time.monotonic() + limit
        while True:
            missing = self._missing()
            if not missing:
                return
            if not self.node.context.ok():
                raise RuntimeError("stopped while waiting for the robot's servers and topics")
            if time.monotonic() >= deadline:
                raise RuntimeError(f"not there after {limit:g} s: {'; '.join(missing)} (is the robot's driver "
                                   "running, on this ROS domain?)")
            time.sleep(0.1)

    def _missing(self) -> list[str]:
        types = self.types
        missing = [f"action server {name} ({types[name]})" for name, client in self.clients.items()
                   if not client.server_is_ready()]
        missing += [f"a subscriber of {name} ({types[name]})" for name, publisher in self.publishers.items()
                    if publisher.get_subscription_count() == 0]
        missing += [f"a publisher of {rule.topic} ({rule.type})" for rule in self.catalogue.sensors
                    if self.node.count_publishers(rule.topic) == 0]
        return sorted(set(missing))

    # -- the robot port ----------------------------------------------------------------------
    def begin(self, command: RobotCommand, now: float) -> None:
        self.run = _Run(command)
        self._next(self.run, now)

    def outcome(self, command: RobotCommand, now: float) -> Outcome | None:
        run = self.run
        if run is None or run.command.dispatch_id != command.dispatch_id:
            return Outcome("failed", "not in flight on this robot")
        if run.wait_until is not None and now >= run.wait_until:
            run.wait_until = None
            self._next(run, now)
        if run.outcome is not None:
            self.run = None
        return run.outcome

    def cancel(self, command: RobotCommand) -> None:
        run, self.run = self.run, None
        if run is not None and run.goal is not None:
            self.log.info(f"cancelling the goal in flight of {run.command.step.text()}")
            run.goal.cancel_goal_async()

    def ready(self) -> bool:
        """Whether every sensor topic has given its first message: readings before that would miss what
        the silent ones sense (a robot's place), and monitoring would plan from a world that is not so."""
        waiting = sorted({rule.topic for rule in self.catalogue.sensors} - set(self.latest))
        if waiting and not self.said_waiting:
            self.said_waiting = True
            self.log.info(f"waiting for the first message on {', '.join(waiting)}")
        return not waiting

    def readings(self) -> list[Reading]:
        found: list[Reading] = []
        for number, rule in enumerate(self.catalogue.sensors):
            if rule.topic in self.latest:
                found += rule.readings(self.latest[rule.topic], self.seen[number])
        unique = {(r.reading, tuple(r.args)): r for r in found}  # two rules may say the same
        return [unique[key] for key in sorted(unique)]

    def apply_event(self, event: RobotEvent) -> None:
        raise ValueError("this robot's sensors see events for themselves (the ros driver takes no injected event)")

    def memory(self) -> dict[str, Any]:
        return {"gone_seen": {str(n): sorted(items) for n, items in self.seen.items()}}

    def restore(self, memory: dict[str, Any]) -> None:
        for number, items in (memory.get("gone_seen") or {}).items():
            if int(number) in self.seen:
                self.seen[int(number)] = set(items)

    # -- one step's commands, in order ---------------------------------------------------------
    def _next(self, run: _Run, now: float) -> None:
        run.index += 1
        run.goal = None
        commands = run.command.commands
        if run.index >= len(commands):
            words = "; ".join(run.said) or "bookkeeping: no robot command"
            run.outcome = Outcome("succeeded", words)
            return
        command = commands[run.index]
        try:
            binding = self.catalogue.binding(command.command)
            kind = import_type(binding.type)
            values = binding.values(list(command.args))
            name = run.server = self._name(binding, run.command, command.robot)
            if binding.kind == "action":
                goal = fill(kind.Goal(), values, command.command)
                self.last_progress.pop(name, None)  # a new goal's first feedback is a line of its own
                future = self.clients[name].send_goal_async(
                    goal, feedback_callback=lambda message, b=binding, n=name: self._progress(b, n, message))
                future.add_done_callback(lambda f, r=run, b=binding: self._accepted(r, b, f))
            else:
                self.publishers[name].publish(fill(kind(), values, command.command))
                self._sent(run, binding, now)
        except Exception as error:  # noqa: BLE001 - a command this robot cannot take fails its step, never the node
            self._end(run, Outcome("failed", f"{command.command}: {error}"))

    def _name(self, binding: Binding, command: RobotCommand, robot: str) -> str:
        """The server (or topic) of the robot performing the command, when each robot has its own: the one
        highToLow names (``robot: "{k}"``), else the first of the step's arguments that is a robot."""
        if not binding.per_robot:
            return binding.name
        robots = self.catalogue.robots
        chosen = robot or next((arg for arg in command.step.args if arg in robots), "")
        if chosen not in robots:
            raise ValueError(f"{command.step.text()}: {binding.command} is performed per robot ({binding.name}), but "
                             f"{'robot ' + repr(chosen) if chosen else 'none of its arguments'} is not one of "
                             f"{', '.join(robots)}")
        return binding.name_for(chosen)

    def _sent(self, run: _Run, binding: Binding, now: float) -> None:
        run.said.append(f"{binding.command} on {run.server}")
        if "after" in binding.done:
            run.wait_until = now + binding.done["after"]
        elif binding.done.get("topic"):
            run.waiting_done = binding.done["topic"]
        else:
            self._next(run, now)

    def _done_callback(self, topic: str) -> Callable[[Any], None]:
        return lambda _message: self._done_message(topic)

    def _done_message(self, topic: str) -> None:
        run = self.run
        if run is not None and run.waiting_done == topic:
            run.waiting_done = ""
            self._next(run, time.monotonic())

    def _accepted(self, run: _Run, binding: Binding, future: Any) -> None:
        try:
            handle = future.result()
        except Exception as error:  # noqa: BLE001 - the goal never reached its server
            if run is self.run:
                self._end(run, Outcome("failed", f"{binding.command}: {run.server} did not take the goal: {error}"))
            return
        if run is not self.run:  # cancelled while the goal was on its way: cancel it on the server too
            if handle is not None and handle.accepted:
                handle.cancel_goal_async()
            return
        if handle is None or not handle.accepted:
            self._end(run, Outcome("failed", f"{binding.command}: {run.server} rejected the goal"))
            return
        run.goal = handle
        handle.get_result_async().add_done_callback(lambda f, r=run, b=binding: self._result(r, b, f))

    def _result(self, run: _Run, binding: Binding, future: Any) -> None:
        if run is not self.run:
            return
        response = future.result()
        result = plain(response.result)
        reason = str(lookup(result, binding.reason) or "") if binding.reason else ""
        succeeded = response.status == GoalStatus.STATUS_SUCCEEDED
        if succeeded and binding.succeeded is not None:
            succeeded = lookup(result, binding.succeeded["field"]) == binding.succeeded["equals"]
        if succeeded:
            run.said.append(f"{binding.command} by {run.server}")
            self._next(run, time.monotonic())
            return
        status = STATUS_WORDS.get(response.status, f"status {response.status}")
        why = f": {reason}" if reason else ""
        self._end(run, Outcome("failed", f"{binding.command}: {run.server} {status}{why}"))

    def _end(self, run: _Run, outcome: Outcome) -> None:
        """A command failed; a bookkeeping step's words are only words: the step itself never fails."""
        if run.command.step.name in self.info.bookkeeping:
            outcome = Outcome("succeeded", f"bookkeeping (its words not performed: {outcome.message})")
        run.outcome = outcome

    def _progress(self, binding: Binding, server: str, message: Any) -> None:
        """A feedback message: a progress line at most every :data:`PROGRESS_EVERY` seconds, the others
        dropped unread."""
        now = time.monotonic()
        if now - self.last_progress.get(server, -PROGRESS_EVERY) < PROGRESS_EVERY:
            return
        self.last_progress[server] = now
        self.log.info(f"progress of {binding.command} on {server}: {plain(message.feedback)}")

    # -- sensors ---------------------------------------------------------------------------------
    def _sensor_callback(self, topic: str) -> Callable[[Any], None]:
        return lambda message: self._sensed(topic, message)

    def _sensed(self, topic: str, message: Any) -> None:
        self.latest[topic] = plain(message)
        now = self.readings()
        if now != self.last_readings:
            self.last_readings = now
            self.changed()
