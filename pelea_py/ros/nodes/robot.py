"""The robot's node: :class:`pelea_py.core.robot_protocol.RobotProtocol` on its topics, over a driver.

The ``driver`` parameter names the robot driver (:mod:`pelea_py.ports.robot`;
``sim``, the simulated robot, by default). The node publishes what the driver's
sensors read — often until monitoring's first word (it starts the session only
once it has heard them), then every ``sensor_period`` seconds — and keeps the
protocol's and the driver's memory before every outcome is told, so a killed
robot comes back in the world it left and receives the command in flight again
(the command topic keeps its last samples).
"""

from __future__ import annotations

import signal
import time

import rclpy

from pelea_py.core import topics
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import RobotEvent
from pelea_py.core.robot_protocol import RobotProtocol
from pelea_py.ports.robot import DRIVERS
from pelea_py.ros.node import PeleaNode, run_node

#: Seconds between sensor readings before the session has started (then ``sensor_period``).
STARTUP_SENSOR_PERIOD = 0.05
#: Seconds between cancelling the robot's command on a stop and ending the node: the cancel request
#: is on its way to the robot's server before the node's DDS participant goes.
STOP_FLUSH = 0.2


class RobotNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("sim_robot")
        self.sensor_period = float(self.param("sensor_period"))
        driver_name = self.param("driver")
        # The topics first, the driver after: discovery goes on in DDS's own threads while the
        # simulated robot reads the PDDL with unified-planning (no callback runs before this
        # constructor has returned).
        self.listen(topics.PLAN, lambda plan: self.tell(self.protocol.on_plan(plan, time.monotonic())))
        self.listen(topics.STATUS, lambda status: self.tell(self.protocol.on_status(status, time.monotonic())))
        self.listen(topics.ROBOT_COMMAND, lambda command: self.tell(self.protocol.on_command(command, time.monotonic())))
        self.publisher(topics.ROBOT_SENSORS)
        self.publisher(topics.ROBOT_FEEDBACK)
        self.listen(topics.ROBOT_EVENTS, self.on_event)
        self.create_timer(0.01, self.on_timer)
        self.stopping: float | None = None  # when SIGINT/SIGTERM came: the command is cancelled, then the node ends
        # Until monitoring's first word, the sensors are sent often: monitoring starts the session
        # only once it has heard them, and waiting for a whole period cost up to that at every start.
        self.sensor_timer = self.create_timer(min(self.sensor_period, STARTUP_SENSOR_PERIOD), self.publish_sensors)
        self.steady = False
        driver = DRIVERS.create(driver_name, self.param, self, self.sensors_changed)
        self.protocol = RobotProtocol(driver, refuse=lambda reason: self.rejections.count(topics.ROBOT_COMMAND, reason))
        for number in (signal.SIGINT, signal.SIGTERM):  # after rclpy's own: the robot is stopped first
            signal.signal(number, self.on_stop_signal)
        self.node_memory()
        memory = self.recall_memory()
        if memory is not None:
            performed = self.protocol.resume(memory)
            self.log.info(f"restarted: {performed} action(s) already performed")

    def on_stop_signal(self, number: int, frame: object) -> None:
        if self.stopping is None:
            self.stopping = time.monotonic()

    def on_timer(self) -> None:
        if self.stopping is None:
            self.tell(self.protocol.on_timer(time.monotonic()))
            return
        self.protocol.stop()  # the goal in flight is cancelled on the robot's server
        if time.monotonic() - self.stopping >= STOP_FLUSH:
            rclpy.try_shutdown()

    def tell(self, messages: list[Outgoing]) -> None:
        """The protocol's messages, its memory kept first (once an outcome is told, a restart must not redo it)."""
        self.emit(messages, keep=self.protocol.memory_changes())

    def sensors_changed(self) -> None:
        """The driver's readings changed between commands (a real robot's sensors): told at once, not
        at the next period, so that monitoring hears an exogenous event as soon as the robot does."""
        if getattr(self, "protocol", None) is not None and self.sensors_ready():
            self.tell([self.protocol.sensors()])

    def sensors_ready(self) -> bool:
        """The driver's word that its sensors have spoken (a driver without ``ready`` always has)."""
        ready = getattr(self.protocol.driver, "ready", None)
        return bool(ready()) if ready is not None else True

    def publish_sensors(self) -> None:
        if not self.sensors_ready():  # a sensor topic still silent: monitoring must not start yet
            return
        self.tell([self.protocol.sensors()])
        if not self.steady and self.protocol.status is not None:  # the session has started: the usual period
            self.steady = True
            self.destroy_timer(self.sensor_timer)
            self.sensor_timer = self.create_timer(self.sensor_period, self.publish_sensors)

    def on_event(self, event: RobotEvent) -> None:
        try:
            self.tell(self.protocol.on_event(event))
        except ValueError as error:  # an event or argument the use case does not have; a real robot's refusal
            self.log.warning(f"rejected event: {error}")
            return
        self.log.info(f"exogenous event {event.name} {' '.join(event.args)}")


def main() -> None:
    run_node(RobotNode)


if __name__ == "__main__":
    main()
