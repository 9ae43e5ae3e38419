"""How each delivery of the topic table is made in DDS: the QoS of writers and readers.

The table (:mod:`pelea_py.core.topics`) says what a late reader must get of each
topic; this is how: the latest sample kept by its writer for state, the last few
for actions and outcomes, a deep reliable queue for news. Readers keep every
sample until taken, so a flood slows a session down and never loses a message.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from pelea_py.core.topics import TABLE, Delivery

#: Commands and results must not be lost (ROSPlan lost feedback with depth 1).
RELIABLE_QUEUE = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100
)
#: The plan, the status and the pending replan request are state, not events: a late or
#: restarted node gets the latest one (a request sent before decision support is up is not lost).
LATCHED = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
)
#: Actions and outcomes (dispatches, commands, results, feedback): the last hundred stay with their
#: writer and reach a restarted reader (readers take a dispatch id once: a restarted highToLow or
#: robot gets the action in flight again and it is done at most once). A writer drops its oldest
#: sample when a newer one would overflow it, acknowledged or not: while a stranger's flood keeps a
#: reader full, a session's outcomes wait with their writer, so it must keep more of them than a
#: flood lasts actions (with ten, the run's trace lost results under a flood; see docs/trust-boundary.md).
REDELIVERED = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
)


def qos_for(topic: str) -> QoSProfile:
    """The writer's QoS of a topic (what a late reader gets: the latest state, the last outcomes)."""
    delivery = TABLE[topic].delivery if topic in TABLE else Delivery.NEWS
    return {Delivery.LATEST: LATCHED, Delivery.RECENT: REDELIVERED}.get(delivery, RELIABLE_QUEUE)


def reader_qos(topic: str) -> QoSProfile:
    """The writer's reliability and durability with a reader that keeps every sample until taken.

    A KEEP_LAST reader drops its oldest sample when a burst overruns it — a stranger's flood
    or two states back to back pushed real messages out before the node took them. A
    reliable KEEP_ALL reader refuses a sample while it is full instead, and the writer sends
    it again later: a flood slows the session down, never loses a real message.
    """
    writer = qos_for(topic)
    return QoSProfile(reliability=writer.reliability, durability=writer.durability,
                      history=HistoryPolicy.KEEP_ALL, depth=writer.depth)
