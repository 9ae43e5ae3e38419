"""HIGHTOLOW: a plan action becomes the robot commands its catalogue lists.

The architecture's own bookkeeping (an island's restorer, the resume before any
island) becomes a command with nothing for the robot to do: it is performed
whatever the catalogue says, and the simulated robot only keeps its world in
step. A step the catalogue cannot translate fails the same way every time, so
its result is ``rejected``: monitoring ends the session with the reason instead
of replanning into the same wall.
"""

from __future__ import annotations

from pelea_py.core.catalogue import CatalogueError, HighToLow
from pelea_py.core.payloads import ActionDispatch, ActionResult, RobotCommand
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.ros.node import PeleaNode, run_node


class HighToLowNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("high_to_low")
        self.remember_senders()  # no other memory: only which messages it took
        usecase = self.param("usecase")
        info = UseCaseInfo.load(usecase) if usecase else None
        self.catalogue = HighToLow(self.param("catalogue"), info)
        self.translated: set[str] = set()  # dispatch ids: one seen again is answered again, marked so
        self.listen("/pelea/action_dispatch", self.on_dispatch)
        self.publisher("/robot/command")
        self.publisher("/pelea/action_result")

    def on_dispatch(self, dispatch: ActionDispatch) -> None:
        again = dispatch.dispatch_id in self.translated
        self.translated.add(dispatch.dispatch_id)
        try:
            commands = self.catalogue.translate(dispatch.step)
        except CatalogueError as error:
            self.log.error(str(error))
            self.send(
                "/pelea/action_result",
                ActionResult(dispatch.dispatch_id, dispatch.plan_id, dispatch.index, dispatch.step, "rejected",
                             f"highToLow catalogue: {error}"),
                again=again,
            )
            return
        self.send("/robot/command", RobotCommand(dispatch.dispatch_id, dispatch.step, commands), again=again)


def main() -> None:
    run_node(HighToLowNode)


if __name__ == "__main__":
    main()
