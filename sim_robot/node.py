"""The simulated robot: ground truth, timed commands, failures, exogenous events, sensors.

It holds the true world (the domain's effects applied by unified-planning's
simulator), performs each command batch after a configurable duration, can fail
it (seeded), applies exogenous events from ``/robot/events``, and publishes only
what its sensors see: the predicates the model marks sensed (every predicate
for a plain PDDL pair).

Like a real robot it performs a command at most once: a command whose dispatch
id it has already completed is answered with that outcome again, one it is
still working on is ignored. The true world, the completed commands and the
scripted failures are kept in its node memory, so a killed robot comes back in
the world it left and receives the command in flight again (the command topic
is latched).

It performs only what monitoring authorized: a command must name the dispatch
the latest status authorizes, with that plan's step (defence in depth behind the
messages' seals). A command that comes before its authorization waits for it; one
that never matches is refused with a log line and never performed.
"""

from __future__ import annotations

import random
import time
from collections import deque

from pelea_py.core.catalogue import LowToHigh
from pelea_py.core.codec import MessageError, from_dict, to_plain
from pelea_py.core.payloads import (
    Plan,
    RobotCommand,
    RobotEvent,
    RobotFeedback,
    SensorReadings,
    StateSnapshot,
    Status,
    Step,
    dispatch_id,
    dispatch_parts,
    snapshot_of,
    state_of,
)
from pelea_py.core.state import WorldState
from pelea_py.core.usecase import UnknownEventError, UseCaseInfo
from pelea_py.ros.node import PeleaNode, run_node
from sim_robot.script import delays, names

#: Commands waiting for their authorization at most (only the next one can be real).
HELD = 8


def _ahead(ident: str, authorized: str) -> bool:
    """Whether dispatch ``ident`` comes after ``authorized`` (a later plan, or later in the same plan)."""
    try:
        return dispatch_parts(ident) > dispatch_parts(authorized)
    except MessageError:
        return False


#: The memory entries of the completed dispatches are named this, then their rank.
DONE = "done "


def _completed(memory: dict) -> list[dict]:
    """The completed dispatches in a robot's memory, in the order it completed them."""
    return [memory[name] for name in sorted(name for name in memory if name.startswith(DONE))]


def performed_in(memory: dict) -> list[tuple[str, Step]]:
    """What the robot really did, in order: (dispatch id, action), from its memory."""
    return [(done["dispatch_id"], from_dict(Step, done["performed"])) for done in _completed(memory) if done["performed"]]


#: Seconds between sensor readings before the session has started (then ``sensor_period``).
STARTUP_SENSOR_PERIOD = 0.05


class SimRobot(PeleaNode):
    def __init__(self) -> None:
        super().__init__("sim_robot")
        usecase = self.param("usecase")
        self.info = UseCaseInfo.load(usecase) if usecase else UseCaseInfo.plain("pddl")
        self.sensors = LowToHigh(self.param("catalogue"))
        self.duration = float(self.param("command_duration"))
        self.failure_probability = float(self.param("failure_probability"))
        self.fail_once = names(self.param("fail_once"))
        self.delay_once = delays(self.param("delay_once"))
        self.clock = delays(self.param("clock"))  # "time-over=600": true 600 s after the first command
        self.clock_started: float | None = None  # wall time, so that a restarted robot keeps the same clock
        self.random = random.Random(int(self.param("seed")))
        self.sensor_period = float(self.param("sensor_period"))
        self.queue: deque[RobotCommand] = deque()
        self.busy_until: float | None = None
        self.status: Status | None = None
        self.plans: dict[int, Plan] = {}
        self.held: dict[str, RobotCommand] = {}  # commands waiting for their authorization
        self.completed: dict[str, tuple[str, str]] = {}  # dispatch id -> (status, message)
        self.performed: list[tuple[str, Step]] = []  # (dispatch id, action): what the robot really did
        self.done_count = 0  # the dispatches completed, one memory entry each
        # The topics first, the task after: discovery goes on in DDS's own threads while
        # unified-planning reads the PDDL (no callback runs before this constructor has returned).
        self.listen("/pelea/plan", self.on_plan)
        self.listen("/pelea/status", self.on_status)
        self.listen("/robot/command", self.on_command)
        self.publisher("/robot/sensors")
        self.publisher("/robot/feedback")
        self.listen("/robot/events", self.on_event)
        self.create_timer(0.01, self.work)
        # Until monitoring's first word, the sensors are sent often: monitoring starts the session
        # only once it has heard them, and waiting for a 0.5 s period cost up to that at every start.
        self.sensor_timer = self.create_timer(min(self.sensor_period, STARTUP_SENSOR_PERIOD), self.publish_sensors)
        self.steady = False
        from pelea_py.core.pddl_input import load_task  # unified-planning

        self.task = load_task(self.param("domain"), self.param("problem"))
        for predicate in self.clock:
            if not self.task.is_fact((predicate,)):
                raise ValueError(f"clock: '{predicate}' is not a predicate without arguments of the domain")
        self.world = self.task.initial_state()
        self.object_types = self.task.object_types()
        self.node_memory()
        self.recall()

    def timed(self, world: WorldState) -> WorldState:
        """The clock's predicates say what the clock says, whatever the actions added or deleted."""
        if not self.clock:
            return world
        elapsed = time.time() - self.clock_started if self.clock_started is not None else 0.0
        over = {(p,) for p, seconds in self.clock.items() if elapsed >= seconds}
        return world.with_changes(add=over, delete={(p,) for p in self.clock} - over)

    def readings(self):
        self.world = self.timed(self.world)
        sensed = sorted(f for f in self.world.facts if self.info.is_sensed(f[0]))
        return [self.sensors.to_reading(f) for f in sensed]

    def publish_sensors(self) -> None:
        self.send("/robot/sensors", SensorReadings(self.readings()))
        if not self.steady and self.status is not None:  # the session has started: the usual period
            self.steady = True
            self.destroy_timer(self.sensor_timer)
            self.sensor_timer = self.create_timer(self.sensor_period, self.publish_sensors)

    def recall(self) -> None:
        memory = self.recall_memory()
        if memory is None:
            return
        self.world = state_of(from_dict(StateSnapshot, memory["world"]))
        done = _completed(memory)
        self.completed = {entry["dispatch_id"]: (entry["status"], entry["message"]) for entry in done}
        self.done_count = max((int(name[len(DONE):]) for name in memory if name.startswith(DONE)), default=0)
        self.performed = performed_in(memory)
        self.fail_once = set(memory["fail_once"])
        self.delay_once = dict(memory["delay_once"])
        self.clock_started = memory.get("clock_started")
        self.log.info(f"restarted: {len(self.performed)} action(s) already performed")

    def keep(self, completed: RobotCommand | None = None) -> None:
        """The true world and the scripted failures, with the command just ``completed`` (an entry of
        its own, written once: the memory's line does not grow with the session)."""
        changes = {
            "world": to_plain(snapshot_of(self.world)),
            "fail_once": sorted(self.fail_once),
            "delay_once": self.delay_once,
            "clock_started": self.clock_started,
        }
        if completed is not None:
            status, message = self.completed[completed.dispatch_id]
            self.done_count += 1  # only a command that succeeded was performed (see complete)
            changes[f"{DONE}{self.done_count:08d}"] = {
                "dispatch_id": completed.dispatch_id, "status": status, "message": message,
                "performed": to_plain(completed.step) if status == "succeeded" else None}
        self.keep_memory(changes)

    def on_command(self, command: RobotCommand) -> None:
        if self.clock_started is None:
            self.clock_started = time.time()
        if command.dispatch_id in self.completed:  # sent again (a restart upstream): answer, do not redo
            status, message = self.completed[command.dispatch_id]
            self.send("/robot/feedback", RobotFeedback(command.dispatch_id, command.step, status, message, self.readings()))
            return
        if any(queued.dispatch_id == command.dispatch_id for queued in self.queue):
            return
        self.held[command.dispatch_id] = command
        self.take_authorized()

    def on_plan(self, plan: Plan) -> None:
        self.plans.setdefault(plan.plan_id, plan)
        self.take_authorized()

    def on_status(self, status: Status) -> None:
        self.status = status
        self.take_authorized()
        self.work()  # the command in progress may be one monitoring stopped waiting for: abandoned now

    def authorized(self) -> tuple[str, Step] | None:
        """The dispatch monitoring's latest status authorizes, with its step (None: none now)."""
        status = self.status
        plan = self.plans.get(status.plan_id) if status is not None and status.phase == "executing" else None
        if plan is None or status is None or status.next_index >= len(plan.steps):  # no plan when no status
            return None
        return dispatch_id(plan.plan_id, status.next_index), plan.steps[status.next_index]

    def take_authorized(self) -> None:
        """Start the held command monitoring authorized; refuse those it never will.

        One ahead of the latest status (its authorization still on its way) waits; one behind
        it, or with another step than the plan's, is refused. So is one held when the session ends.
        """
        authorized = self.authorized()
        finished = self.status is not None and self.status.phase == "finished"
        for ident, command in list(self.held.items()):
            if authorized is not None and ident == authorized[0] and command.step == authorized[1]:
                del self.held[ident]
                self.queue.append(command)
                self.work()  # an instantaneous command completes now, not at the next tick
            elif finished or (authorized is not None and not _ahead(ident, authorized[0])):
                del self.held[ident]
                self.rejections.count("/robot/command", f"{ident} {command.step.text()} is not the step monitoring "
                                      "authorized: not performed")
        while len(self.held) > HELD:
            self.held.pop(next(iter(self.held)))

    def work(self) -> None:
        while self.queue:
            now = time.monotonic()
            head = self.queue[0]
            if self.busy_until is None:
                extra = self.delay_once.pop(head.step.name, 0.0)
                self.busy_until = now + self.duration * len(head.commands) + extra  # bookkeeping: none
            if now < self.busy_until and not self.superseded(head):
                return
            self.queue.popleft()
            self.busy_until = None
            self.complete(head)

    def superseded(self, command: RobotCommand) -> bool:
        """Whether monitoring stopped waiting for ``command`` while it ran (its time ran out, or the
        session ended): its step is no longer the one authorized. Finished now, it would be done a
        second time once the replan sends it again (a coin inserted twice). Not judged before a
        status has come (a restarted robot has heard none yet)."""
        if self.status is None:
            return False
        authorized = self.authorized()
        return authorized is None or authorized[0] != command.dispatch_id

    def complete(self, command: RobotCommand) -> None:
        step = command.step
        report = ", ".join(f"{c.command}({' '.join(c.args)})" for c in command.commands)
        status, message = "succeeded", report or "bookkeeping: no robot command"
        if self.superseded(command):  # abandoned, as a robot cancels what it was told to stop: no effect
            status, message = "failed", "abandoned: monitoring stopped waiting for it (its time ran out); not performed"
        elif not command.commands:  # the architecture's bookkeeping: nothing physical can fail
            status, message = self.perform(command.dispatch_id, step, message)
        elif step.name in self.fail_once:
            self.fail_once.discard(step.name)
            status, message = "failed", "commanded failure (fail_once)"
        elif self.random.random() < self.failure_probability:
            status, message = "failed", "random failure"
        else:
            status, message = self.perform(command.dispatch_id, step, message)
        self.completed[command.dispatch_id] = (status, message)
        self.keep(command)  # before the feedback: once announced, a restart must not do it again
        # The feedback carries the readings: no sensor message besides it (it was one more message
        # through lowToHigh and monitoring at every action, on the way of the next one).
        self.send("/robot/feedback", RobotFeedback(command.dispatch_id, step, status, message, self.readings()))

    def perform(self, dispatch_id: str, step: Step, report: str) -> tuple[str, str]:
        """Apply the action to the true world, if the world allows it."""
        try:
            successor = self.task.apply(self.timed(self.world), step.name, step.args)
        except Exception as error:  # an action or object this world does not have
            return "failed", f"{step.text()} cannot be done: {error}"
        if successor is None:
            return "failed", f"{step.text()} cannot be done: its preconditions do not hold"
        self.world = self.timed(successor)
        self.performed.append((dispatch_id, step))
        return "succeeded", report

    def on_event(self, event: RobotEvent) -> None:
        try:
            self.info.event(event.name).check_objects(event.args, self.object_types)
            self.world = self.info.apply_event(self.world, event.name, event.args)
        except UnknownEventError as error:
            self.log.warning(f"rejected event: {error}")
            return
        self.keep()
        self.publish_sensors()
        self.log.info(f"exogenous event {event.name} {' '.join(event.args)}")


def main() -> None:
    run_node(SimRobot)


if __name__ == "__main__":
    main()
