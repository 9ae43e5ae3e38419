"""HIGHTOLOW: a plan action becomes the robot commands its catalogue lists."""

from __future__ import annotations

from pelea_py.catalogue import CatalogueError, HighToLow
from pelea_py.messages import ActionDispatch, ActionResult, RobotCommand
from pelea_py.ros import PeleaNode, run_node


class HighToLowNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("high_to_low")
        self.catalogue = HighToLow(self.param("catalogue", ""))
        self.listen("/pelea/action_dispatch", self.on_dispatch)
        self.publisher("/robot/command")
        self.publisher("/pelea/action_result")

    def on_dispatch(self, dispatch: ActionDispatch) -> None:
        try:
            commands = self.catalogue.translate(dispatch.step)
        except CatalogueError as error:
            self.get_logger().error(str(error))
            self.send(
                "/pelea/action_result",
                ActionResult(dispatch.dispatch_id, dispatch.plan_id, dispatch.index, dispatch.step, "failed", str(error)),
            )
            return
        self.send("/robot/command", RobotCommand(dispatch.dispatch_id, dispatch.step, commands))


def main() -> None:
    run_node(HighToLowNode)


if __name__ == "__main__":
    main()
