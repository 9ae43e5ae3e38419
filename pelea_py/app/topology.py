"""Which nodes a session is made of, what runs each, and on which side of the robot's link it sits.

The launcher starts what a topology lists, in its order, instead of a list of its
own. The standard one is the paper's architecture: monitoring, decision support
and execution plan and decide (the server's side); the robot node and the two
translators, highToLow and lowToHigh, are the robot's side (what would run on
the robot's own computer). Each node's name is the one its parameters, log file
and memory are found under.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class NodeSpec:
    name: str
    module: str  # run as ``python -m MODULE --ros-args --params-file FILE``
    side: str  # "server" or "robot"


@dataclass(frozen=True)
class Topology:
    nodes: tuple[NodeSpec, ...]

    def names(self) -> list[str]:
        return [node.name for node in self.nodes]

    def module(self, name: str) -> str:
        return next(node.module for node in self.nodes if node.name == name)

    def side(self, side: str) -> Topology:
        """The nodes of one side only, in the same order."""
        return Topology(tuple(node for node in self.nodes if node.side == side))


#: Started in this order: the two that load the task with unified-planning (the longest start) first.
STANDARD = Topology((
    NodeSpec("monitoring", "pelea_py.ros.nodes.monitoring", "server"),
    NodeSpec("sim_robot", "pelea_py.ros.nodes.robot", "robot"),
    NodeSpec("decision_support", "pelea_py.ros.nodes.decision_support", "server"),
    NodeSpec("execution", "pelea_py.ros.nodes.execution", "server"),
    NodeSpec("high_to_low", "pelea_py.ros.nodes.high_to_low", "robot"),
    NodeSpec("low_to_high", "pelea_py.ros.nodes.low_to_high", "robot"),
))
