"""The robot port: what the robot's side of the architecture needs of a robot, and the drivers by name.

The protocol every robot keeps — perform only the step monitoring authorized,
at most once, hold a command whose authorization is on its way, abandon one
monitoring stopped waiting for — is the core's
(:class:`pelea_py.core.robot_protocol.RobotProtocol`), as PlanSys2 keeps it in
``ActionExecutorClient`` and a performer overrides ``do_work()``. A driver only
performs: it begins a step's commands, says when and how they ended, cancels
them, and reports what its sensors read. ``sim`` is the simulated robot
(:mod:`sim_robot.driver`); ``ros`` sends each command to a ROS 2 action server or
topic as a robot catalogue says (:mod:`pelea_py.ros.skills_driver`, docs/robots.md);
another driver plugs in with
:meth:`DriverRegistry.register` and ``--set sim_robot.driver=NAME``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

from pelea_py.core.payloads import Outcome, Reading, RobotCommand, RobotEvent
from pelea_py.ports.registry import load


class RobotDriver(Protocol):
    """Performs the commands of one step at a time (the protocol around it decides which, and when).

    A step with no commands is the architecture's bookkeeping (a restorer): nothing physical
    to do, and it never fails; a driver acknowledges it (a simulated one keeps its world in step).
    """

    def begin(self, command: RobotCommand, now: float) -> None:
        """Start performing ``command``'s commands, in order."""

    def outcome(self, command: RobotCommand, now: float) -> Outcome | None:
        """How ``command`` ended, once it has; None while the robot is still at it."""

    def cancel(self, command: RobotCommand) -> None:
        """Stop ``command`` without its effects: monitoring stopped waiting for it."""

    def ready(self) -> bool:
        """Whether the sensors have reported at all yet: no reading is told before (a robot whose topics
        are still silent would seem to sense nothing)."""

    def readings(self) -> list[Reading]:
        """What the robot's sensors report now (a reading not listed is false)."""

    def apply_event(self, event: RobotEvent) -> None:
        """An exogenous event, for a simulated world (``pelea inject``); a real robot's sensors see
        events for themselves, and its driver refuses this with a :class:`ValueError`."""

    def memory(self) -> dict[str, Any]:
        """What a restarted driver must find again (JSON): kept before each outcome is told."""

    def restore(self, memory: dict[str, Any]) -> None:
        """Take up what :meth:`memory` kept, after a restart."""


#: Makes a driver from the robot node's settings: ``setting(name)`` gives one of its parameters, ``host``
#: is the robot's ROS node (for a driver whose robot speaks ROS 2), ``changed()`` publishes the
#: readings at once (a driver whose sensors change between its commands calls it).
DriverFactory = Callable[[Callable[[str], Any], Any, Callable[[], None]], RobotDriver]


class DriverRegistry:
    """Driver names -> the ``module:callable`` making them, imported only when a session asks for it."""

    def __init__(self) -> None:
        self._named: dict[str, str] = {}

    def register(self, name: str, where: str) -> None:
        self._named[name] = where

    def names(self) -> list[str]:
        return sorted(self._named)

    def create(self, name: str, setting: Callable[[str], Any], host: Any = None,
               changed: Callable[[], None] = lambda: None) -> RobotDriver:
        if name not in self._named:
            raise ValueError(f"unknown robot driver '{name}' (drivers: {', '.join(self.names())})")
        driver: RobotDriver = load(self._named[name])(setting, host, changed)
        return driver


DRIVERS = DriverRegistry()
DRIVERS.register("sim", "sim_robot.driver:SimulatedDriver.from_settings")
DRIVERS.register("ros", "pelea_py.ros.skills_driver:RosSkillsDriver.from_settings")
