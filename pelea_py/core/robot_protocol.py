"""The robot's side of the protocol without ROS: only the authorized step, at most once.

Every robot, simulated or real, keeps it, whatever its driver
(:class:`pelea_py.ports.robot.RobotDriver`) does with the commands:
- it performs a command only when it names the dispatch monitoring's latest status
  authorizes, with that plan's step (defence in depth behind the messages' seals);
  one that comes before its authorization waits for it (held); one that never
  matches is refused with a reason and never performed;
- it performs a dispatch at most once: one already completed is answered with
  that outcome again, one still in progress is ignored;
- it abandons, without its effects, a command monitoring stopped waiting for (its
  time ran out, or the session ended): finished, it would be done a second time
  once the replan sends it again.
The completed dispatches are kept in the node's memory (one entry each, before
the feedback is told), so a killed robot comes back knowing what it did.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from pelea_py.core import topics
from pelea_py.core.authorization import authorized_step, comes_after
from pelea_py.core.codec import from_dict, to_plain
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import (
    Outcome,
    Plan,
    RobotCommand,
    RobotEvent,
    RobotFeedback,
    SensorReadings,
    Status,
    Step,
)

if TYPE_CHECKING:  # the port: drivers implement it, the protocol only calls it
    from pelea_py.ports.robot import RobotDriver

#: Commands waiting for their authorization at most (only the next one can be real).
HELD = 8
#: The memory entries of the completed dispatches are named this, then their rank.
DONE = "done "
ABANDONED = "abandoned: monitoring stopped waiting for it (an event, its time-out, or the session's end); not performed"


def _completed(memory: dict) -> list[dict]:
    """The completed dispatches in a robot's memory, in the order it completed them."""
    return [memory[name] for name in sorted(name for name in memory if name.startswith(DONE))]


def performed_in(memory: dict) -> list[tuple[str, Step]]:
    """What the robot really did, in order: (dispatch id, action), from its memory."""
    return [(done["dispatch_id"], from_dict(Step, done["performed"])) for done in _completed(memory) if done["performed"]]


class RobotProtocol:
    """One robot's session: every ``on_*`` returns what to publish, in order."""

    def __init__(self, driver: RobotDriver, refuse: Callable[[str], None] = lambda reason: None) -> None:
        self.driver = driver
        self.refuse = refuse
        self.status: Status | None = None
        self.plans: dict[int, Plan] = {}
        self.held: dict[str, RobotCommand] = {}  # commands waiting for their authorization
        self.queue: deque[RobotCommand] = deque()
        self.begun = False  # whether the driver has begun the queue's head
        self.completed: dict[str, tuple[str, str]] = {}  # dispatch id -> (status, message)
        self.done_count = 0  # the dispatches completed, one memory entry each
        self._changes: dict[str, Any] | None = None  # memory to keep before the next messages

    # -- inputs --------------------------------------------------------------------------
    def on_plan(self, plan: Plan, now: float) -> list[Outgoing]:
        self.plans.setdefault(plan.plan_id, plan)
        return self.take_authorized(now)

    def on_status(self, status: Status, now: float) -> list[Outgoing]:
        self.status = status
        # The command in progress may be one monitoring stopped waiting for: abandoned now.
        return self.take_authorized(now) + self.work(now)

    def on_command(self, command: RobotCommand, now: float) -> list[Outgoing]:
        if command.dispatch_id in self.completed:  # sent again (a restart upstream): answer, do not redo
            status, message = self.completed[command.dispatch_id]
            return [self.feedback(command, Outcome(status, message))]
        if any(queued.dispatch_id == command.dispatch_id for queued in self.queue):
            return []
        self.held[command.dispatch_id] = command
        return self.take_authorized(now)

    def on_timer(self, now: float) -> list[Outgoing]:
        return self.work(now)

    def on_event(self, event: RobotEvent) -> list[Outgoing]:
        """An exogenous event for a simulated world: applied, kept, and sensed at once."""
        self.driver.apply_event(event)
        self._keep()
        return [self.sensors()]

    def sensors(self) -> Outgoing:
        return Outgoing(topics.ROBOT_SENSORS, SensorReadings(self.driver.readings()))

    # -- decisions -----------------------------------------------------------------------
    def authorized(self) -> tuple[str, int, Step] | None:
        """The dispatch monitoring's latest status authorizes, with its step (None: none now)."""
        return authorized_step(self.status, self.plans)

    def take_authorized(self, now: float) -> list[Outgoing]:
        """Start the held command monitoring authorized; refuse those it never will.

        One ahead of the latest status (its authorization still on its way) waits; one behind
        it, or with another step than the plan's, is refused. So is one held when the session ends.
        """
        authorized = self.authorized()
        finished = self.status is not None and self.status.phase == "finished"
        out: list[Outgoing] = []
        for ident, command in list(self.held.items()):
            if authorized is not None and ident == authorized[0] and command.step == authorized[2]:
                del self.held[ident]
                self.queue.append(command)
                out += self.work(now)  # an instantaneous command completes now, not at the next tick
            elif finished or (authorized is not None and not comes_after(ident, authorized[0])):
                del self.held[ident]
                self.refuse(f"{ident} {command.step.text()} is not the step monitoring authorized: not performed")
        while len(self.held) > HELD:
            self.held.pop(next(iter(self.held)))
        return out

    def work(self, now: float) -> list[Outgoing]:
        """The queue's commands, one after the other, as far as the driver has done them."""
        out: list[Outgoing] = []
        while self.queue:
            head = self.queue[0]
            if not self.begun:
                self.driver.begin(head, now)
                self.begun = True
            outcome = self.outcome_of(head, now)
            if outcome is None:
                return out
            self.queue.popleft()
            self.begun = False
            out.append(self.complete(head, outcome))
        return out

    def outcome_of(self, command: RobotCommand, now: float) -> Outcome | None:
        """The driver's outcome; abandoned, without its effects, as a robot cancels what it was told
        to stop, once monitoring no longer waits for it."""
        if self.superseded(command):
            self.driver.cancel(command)
            return Outcome("failed", ABANDONED)
        return self.driver.outcome(command, now)

    def superseded(self, command: RobotCommand) -> bool:
        """Whether monitoring stopped waiting for ``command`` while it ran (its time ran out, or the
        session ended): its step is no longer the one authorized. Not judged before a status has
        come (a restarted robot has heard none yet)."""
        if self.status is None:
            return False
        authorized = self.authorized()
        return authorized is None or authorized[0] != command.dispatch_id

    def complete(self, command: RobotCommand, outcome: Outcome) -> Outgoing:
        """Record the outcome (kept before it is told: once announced, a restart must not redo it)."""
        self.completed[command.dispatch_id] = (outcome.status, outcome.message)
        self.done_count += 1
        self._keep({f"{DONE}{self.done_count:08d}": {
            "dispatch_id": command.dispatch_id, "status": outcome.status, "message": outcome.message,
            "performed": to_plain(command.step) if outcome.status == "succeeded" else None}})
        # The feedback carries the readings: no sensor message besides it (it was one more message
        # through lowToHigh and monitoring at every action, on the way of the next one).
        return self.feedback(command, outcome)

    def feedback(self, command: RobotCommand, outcome: Outcome) -> Outgoing:
        return Outgoing(topics.ROBOT_FEEDBACK, RobotFeedback(command.dispatch_id, command.step, outcome.status,
                                                            outcome.message, self.driver.readings()))

    def stop(self) -> None:
        """The robot's side is stopping (Ctrl-C, its launcher's stop): the command in progress is cancelled on
        the robot, not finished — a real robot would otherwise go on moving for a session that has ended.
        Nothing is recorded: a restarted robot begins it again if monitoring still authorizes it."""
        if self.begun and self.queue:
            self.driver.cancel(self.queue[0])
            self.begun = False

    # -- memory ----------------------------------------------------------------------------
    def _keep(self, entries: dict[str, Any] | None = None) -> None:
        self._changes = {**(self._changes or {}), **self.driver.memory(), **(entries or {})}

    def memory_changes(self) -> dict[str, Any] | None:
        """What to keep before the messages just returned are sent (None: nothing changed)."""
        changes, self._changes = self._changes, None
        return changes

    def resume(self, memory: dict[str, Any]) -> int:
        """Take up what a previous run kept; returns how many actions it had performed."""
        self.driver.restore(memory)
        done = _completed(memory)
        self.completed = {entry["dispatch_id"]: (entry["status"], entry["message"]) for entry in done}
        self.done_count = max((int(name[len(DONE):]) for name in memory if name.startswith(DONE)), default=0)
        return len(performed_in(memory))
