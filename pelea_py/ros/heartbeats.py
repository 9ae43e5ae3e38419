"""A split run's link in the ROS ring: the heartbeats a side sends, and the other side's, followed.

The launcher's observer sends them; it and every node of the side follow the other side's
with one :class:`LinkFollower` (the decisions are :class:`pelea_py.core.link.LinkWatch`'s):
a loss and its end said once, the give-up reason, and the session clock that stops while
the other side is silent.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from rclpy.node import Node
from std_msgs.msg import String

from pelea_py.core import topics
from pelea_py.core.link import BEAT_EVERY, LinkWatch
from pelea_py.core.payloads import Heartbeat
from pelea_py.core.topics import ros_name
from pelea_py.ros.envelope import SessionWire
from pelea_py.ros.qos import qos_for, reader_qos


def send_heartbeats(node: Node, wire: SessionWire, side: str) -> None:
    """This side (``server`` or ``robot``) says it is alive every :data:`BEAT_EVERY` seconds."""
    beats = node.create_publisher(String, ros_name(topics.HEARTBEAT), qos_for(topics.HEARTBEAT))
    node.create_timer(BEAT_EVERY, lambda: beats.publish(String(data=wire.encode(topics.HEARTBEAT, Heartbeat(side)))))


class LinkFollower:
    """The other side's heartbeats, heard by ``node``; each line to say goes to ``say``."""

    def __init__(self, node: Node, wire: SessionWire, other_side: str, say: Callable[[str], None]) -> None:
        self.watch = LinkWatch(f"the {other_side} side")
        self.wire, self.other_side, self.say = wire, other_side, say
        self.gone = ""  # why the other side is given up (a link lost for too long)
        node.create_subscription(String, ros_name(topics.HEARTBEAT), self._heard, reader_qos(topics.HEARTBEAT))
        node.create_timer(BEAT_EVERY / 2, self._look)

    def _heard(self, message: String) -> None:
        try:
            beat = self.wire.decode(topics.HEARTBEAT, message.data, Heartbeat).body
        except ValueError:  # not this session's (MessageError, AuthError): only the other side's counts
            return
        if isinstance(beat, Heartbeat) and beat.side == self.other_side:
            self._tell(self.watch.heard(time.monotonic()))

    def _look(self) -> None:
        now = time.monotonic()
        self._tell(self.watch.check(now))
        self.gone = self.watch.given_up(now) or ""

    def _tell(self, line: str | None) -> None:
        if line:
            self.say(line)

    def session_time(self) -> float:
        """Monotonic, but stopped while the other side is silent: nothing can be answered then."""
        now = time.monotonic()
        return now - self.watch.paused(now)
