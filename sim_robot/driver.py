"""The simulated robot, as a driver: ground truth, timed commands, scripted failures, events, sensors.

It holds the true world (the domain's effects applied by unified-planning's
simulator), performs each command batch after a configurable duration, can fail
it (seeded, or once by name: ``fail_once``), takes longer once (``delay_once``),
applies exogenous events, and reports only what its sensors see: the predicates
the model marks sensed (every predicate for a plain PDDL pair). A clock can make
predicates true some seconds after the robot's first command (``clock``). The
protocol around it — only the authorized step, at most once — is the core's
(:class:`pelea_py.core.robot_protocol.RobotProtocol`).
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from typing import Any

from pelea_py.core.catalogue import LowToHigh
from pelea_py.core.codec import from_dict, to_plain
from pelea_py.core.payloads import (
    Outcome,
    Reading,
    RobotCommand,
    RobotEvent,
    StateSnapshot,
    Step,
    snapshot_of,
    state_of,
)
from pelea_py.core.state import WorldState
from pelea_py.core.usecase import UseCaseInfo
from sim_robot.script import delays, names


class SimulatedDriver:
    def __init__(self, task: Any, info: UseCaseInfo, sensors: LowToHigh, *, duration: float = 0.1,
                 failure_probability: float = 0.0, seed: int = 0, fail_once: str = "", delay_once: str = "",
                 clock: str = "") -> None:
        self.task = task
        self.info = info
        self.sensors = sensors
        self.duration = duration
        self.failure_probability = failure_probability
        self.random = random.Random(seed)
        self.fail_once = names(fail_once)
        self.delay_once = delays(delay_once)
        self.clock = delays(clock)  # "time-over=600": true 600 s after the first command
        for predicate in self.clock:
            if not task.is_fact((predicate,)):
                raise ValueError(f"clock: '{predicate}' is not a predicate without arguments of the domain")
        self.clock_started: float | None = None  # wall time, so that a restarted robot keeps the same clock
        self.world: WorldState = task.initial_state()
        self.object_types = task.object_types()
        self.busy_until: float | None = None

    @classmethod
    def from_settings(cls, setting: Callable[[str], Any], host: Any = None,
                      changed: Callable[[], None] = lambda: None) -> SimulatedDriver:
        """The driver the robot node's parameters describe (the task read with unified-planning); its
        world changes only through its commands and events, so it needs neither the node nor ``changed``."""
        from pelea_py.core.pddl_input import load_task  # unified-planning

        usecase = setting("usecase")
        return cls(load_task(setting("domain"), setting("problem")),
                   UseCaseInfo.load(usecase) if usecase else UseCaseInfo.plain("pddl"),
                   LowToHigh(setting("catalogue")),
                   duration=float(setting("command_duration")),
                   failure_probability=float(setting("failure_probability")), seed=int(setting("seed")),
                   fail_once=setting("fail_once"), delay_once=setting("delay_once"), clock=setting("clock"))

    # -- the robot port --------------------------------------------------------------------
    def begin(self, command: RobotCommand, now: float) -> None:
        if self.clock_started is None:
            self.clock_started = time.time()
        extra = self.delay_once.pop(command.step.name, 0.0)
        self.busy_until = now + self.duration * len(command.commands) + extra  # bookkeeping: none

    def outcome(self, command: RobotCommand, now: float) -> Outcome | None:
        if self.busy_until is not None and now < self.busy_until:
            return None
        self.busy_until = None
        step = command.step
        report = ", ".join(f"{c.command}({' '.join(c.args)})" for c in command.commands)
        if not command.commands or step.name in self.info.bookkeeping:  # bookkeeping (its words at most): never fails
            return self.perform(step, report or "bookkeeping: no robot command")
        if step.name in self.fail_once:
            self.fail_once.discard(step.name)
            return Outcome("failed", "commanded failure (fail_once)")
        if self.random.random() < self.failure_probability:
            return Outcome("failed", "random failure")
        return self.perform(step, report)

    def cancel(self, command: RobotCommand) -> None:
        self.busy_until = None

    def ready(self) -> bool:
        return True  # its world is its own: sensed from the start

    def readings(self) -> list[Reading]:
        self.world = self.timed(self.world)
        sensed = sorted(f for f in self.world.facts if self.info.is_sensed(f[0]))
        return [self.sensors.to_reading(f) for f in sensed]

    def apply_event(self, event: RobotEvent) -> None:
        self.info.event(event.name).check_objects(event.args, self.object_types)
        self.world = self.info.apply_event(self.world, event.name, event.args)

    def memory(self) -> dict[str, Any]:
        return {
            "world": to_plain(snapshot_of(self.world)),
            "fail_once": sorted(self.fail_once),
            "delay_once": self.delay_once,
            "clock_started": self.clock_started,
        }

    def restore(self, memory: dict[str, Any]) -> None:
        self.world = state_of(from_dict(StateSnapshot, memory["world"]))
        self.fail_once = set(memory["fail_once"])
        self.delay_once = dict(memory["delay_once"])
        self.clock_started = memory.get("clock_started")

    # -- the simulated world -----------------------------------------------------------------
    def timed(self, world: WorldState) -> WorldState:
        """The clock's predicates say what the clock says, whatever the actions added or deleted."""
        if not self.clock:
            return world
        elapsed = time.time() - self.clock_started if self.clock_started is not None else 0.0
        over = {(p,) for p, seconds in self.clock.items() if elapsed >= seconds}
        return world.with_changes(add=over, delete={(p,) for p in self.clock} - over)

    def perform(self, step: Step, report: str) -> Outcome:
        """Apply the action to the true world, if the world allows it."""
        try:
            successor = self.task.apply(self.timed(self.world), step.name, step.args)
        except Exception as error:  # an action or object this world does not have
            return Outcome("failed", f"{step.text()} cannot be done: {error}")
        if successor is None:
            return Outcome("failed", f"{step.text()} cannot be done: its preconditions do not hold")
        self.world = self.timed(successor)
        return Outcome("succeeded", report)
