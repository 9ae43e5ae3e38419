"""LOWTOHIGH's node: :class:`pelea_py.core.translation.LowToHighDecisions` on its topics."""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.catalogue import LowToHigh
from pelea_py.core.translation import LowToHighDecisions
from pelea_py.ros.node import PeleaNode, run_node


class LowToHighNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("low_to_high")
        self.remember_senders()  # no other memory: only which messages it took
        self.decisions = LowToHighDecisions(LowToHigh(self.param("catalogue")))
        self.listen(topics.ROBOT_SENSORS, lambda readings: self.emit(self.decisions.on_sensors(readings)))
        self.publisher(topics.STATE)
        self.publisher(topics.ACTION_RESULT)
        self.listen(topics.ROBOT_FEEDBACK, lambda feedback: self.emit(self.decisions.on_feedback(feedback)))


def main() -> None:
    run_node(LowToHighNode)


if __name__ == "__main__":
    main()
