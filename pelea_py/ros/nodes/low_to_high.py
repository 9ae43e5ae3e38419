"""LOWTOHIGH: sensor readings become predicates; robot feedback becomes action results."""

from __future__ import annotations

from pelea_py.core.catalogue import LowToHigh
from pelea_py.core.payloads import ActionResult, Reading, RobotFeedback, SensorReadings, StateSnapshot, dispatch_parts
from pelea_py.ros.node import PeleaNode, run_node


class LowToHighNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("low_to_high")
        self.remember_senders()  # no other memory: only which messages it took
        self.catalogue = LowToHigh(self.param("catalogue"))
        self.listen("/robot/sensors", self.on_sensors)
        self.publisher("/pelea/state")
        self.publisher("/pelea/action_result")
        self.reported: set[str] = set()  # dispatch ids whose result went out: a repeat is marked so
        self.listen("/robot/feedback", self.on_feedback)

    def snapshot(self, readings: list[Reading]) -> StateSnapshot:
        atoms = {self.catalogue.to_atom(r) for r in readings}
        return StateSnapshot(facts=[list(a) for a in sorted(a for a in atoms if a is not None)])

    def on_sensors(self, message: SensorReadings) -> None:
        self.send("/pelea/state", self.snapshot(message.readings))

    def on_feedback(self, feedback: RobotFeedback) -> None:
        plan_id, index = dispatch_parts(feedback.dispatch_id)
        again = feedback.dispatch_id in self.reported
        self.reported.add(feedback.dispatch_id)
        status = "succeeded" if feedback.status == "succeeded" else "failed"
        self.send(
            "/pelea/action_result",
            ActionResult(feedback.dispatch_id, plan_id, index, feedback.step, status, feedback.message,
                         self.snapshot(feedback.readings)),
            again=again,
        )


def main() -> None:
    run_node(LowToHighNode)


if __name__ == "__main__":
    main()
