"""HIGHTOLOW's node: :class:`pelea_py.core.translation.HighToLowDecisions` on its topics."""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.catalogue import HighToLow
from pelea_py.core.translation import HighToLowDecisions
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.ros.node import PeleaNode, run_node


class HighToLowNode(PeleaNode):
    def __init__(self) -> None:
        super().__init__("high_to_low")
        self.remember_senders()  # no other memory: only which messages it took
        usecase = self.param("usecase")
        info = UseCaseInfo.load(usecase) if usecase else None
        self.decisions = HighToLowDecisions(HighToLow(self.param("catalogue"), info), log=self.log.error)
        self.listen(topics.ACTION_DISPATCH, lambda dispatch: self.emit(self.decisions.on_dispatch(dispatch)))
        self.publisher(topics.ROBOT_COMMAND)
        self.publisher(topics.ACTION_RESULT)


def main() -> None:
    run_node(HighToLowNode)


if __name__ == "__main__":
    main()
