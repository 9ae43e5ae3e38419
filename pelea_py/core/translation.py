"""highToLow's and lowToHigh's decisions without ROS: plan actions to robot commands, readings to facts.

HIGHTOLOW turns a dispatched action into the robot commands its catalogue lists.
The architecture's own bookkeeping (an island's restorer, the resume before any
island) becomes a command with nothing for the robot to do. A step the catalogue
cannot translate fails the same way every time, so its result is ``rejected``:
monitoring ends the session with the reason instead of replanning into the same
wall. LOWTOHIGH turns the robot's readings into the sensed state and its
feedback into action results. Both mark an answer they give a second time for the
same dispatch (``again``): a reader told it once already takes it as the same.
"""

from __future__ import annotations

from collections.abc import Callable

from pelea_py.core import topics
from pelea_py.core.catalogue import CatalogueError, HighToLow, LowToHigh
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.payloads import (
    ActionDispatch,
    ActionResult,
    Reading,
    RobotCommand,
    RobotFeedback,
    SensorReadings,
    StateSnapshot,
    dispatch_parts,
)


class HighToLowDecisions:
    def __init__(self, catalogue: HighToLow, log: Callable[[str], None] = lambda text: None) -> None:
        self.catalogue = catalogue
        self.log = log
        self.translated: set[str] = set()  # dispatch ids: one seen again is answered again, marked so

    def on_dispatch(self, dispatch: ActionDispatch) -> list[Outgoing]:
        again = dispatch.dispatch_id in self.translated
        self.translated.add(dispatch.dispatch_id)
        try:
            commands = self.catalogue.translate(dispatch.step)
        except CatalogueError as error:
            self.log(str(error))
            result = ActionResult(dispatch.dispatch_id, dispatch.plan_id, dispatch.index, dispatch.step, "rejected",
                                  f"highToLow catalogue: {error}")
            return [Outgoing(topics.ACTION_RESULT, result, again=again)]
        return [Outgoing(topics.ROBOT_COMMAND, RobotCommand(dispatch.dispatch_id, dispatch.step, commands), again=again)]


class LowToHighDecisions:
    def __init__(self, catalogue: LowToHigh) -> None:
        self.catalogue = catalogue
        self.reported: set[str] = set()  # dispatch ids whose result went out: a repeat is marked so

    def snapshot(self, readings: list[Reading]) -> StateSnapshot:
        atoms = {self.catalogue.to_atom(r) for r in readings}
        return StateSnapshot(facts=[list(a) for a in sorted(a for a in atoms if a is not None)])

    def on_sensors(self, message: SensorReadings) -> list[Outgoing]:
        return [Outgoing(topics.STATE, self.snapshot(message.readings))]

    def on_feedback(self, feedback: RobotFeedback) -> list[Outgoing]:
        plan_id, index = dispatch_parts(feedback.dispatch_id)
        again = feedback.dispatch_id in self.reported
        self.reported.add(feedback.dispatch_id)
        status = "succeeded" if feedback.status == "succeeded" else "failed"
        result = ActionResult(feedback.dispatch_id, plan_id, index, feedback.step, status, feedback.message,
                              self.snapshot(feedback.readings))
        return [Outgoing(topics.ACTION_RESULT, result, again=again)]
