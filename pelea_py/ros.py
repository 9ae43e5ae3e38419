"""What every pelea node shares: QoS, JSON topics that never crash a node, the spin loop, the environment.

Measured pitfalls this module exists for (DESIGN.md §3): an executor with no
timer can ignore SIGTERM, so nodes spin with ``spin_once`` and a timeout; a
malformed message must be logged and dropped, never raised; discovery must
stay on this machine.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
import uuid
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from pelea_py import parameters
from pelea_py.processes import stop_children
from pelea_py.messages import TOPICS, MessageError, decode, encode

#: Commands and results must not be lost (ROSPlan lost feedback with depth 1).
RELIABLE_QUEUE = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100
)
#: The plan, the status and the pending replan request are state, not events: a late or
#: restarted node gets the latest one (a request sent before decision support is up is not lost).
#: The action in flight (dispatch, command) is latched too: a restarted highToLow or robot
#: receives it again and, the dispatch id being the same, does it at most once.
LATCHED = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
)
LATCHED_TOPICS = frozenset(
    {"/pelea/plan", "/pelea/status", "/pelea/replan_request", "/pelea/action_dispatch", "/robot/command"}
)
#: Outcomes a restarted reader must not miss: the last few stay with their writer and reach it
#: on restart (readers ignore a dispatch id they have already taken).
REDELIVERED = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
)
REDELIVERED_TOPICS = frozenset({"/pelea/action_result", "/robot/feedback"})


def qos_for(topic: str) -> QoSProfile:
    if topic in LATCHED_TOPICS:
        return LATCHED
    return REDELIVERED if topic in REDELIVERED_TOPICS else RELIABLE_QUEUE


def ros_environment(domain_id: int, base: dict[str, str] | None = None, log_dir: Path | None = None) -> dict[str, str]:
    """The environment every pelea process runs in: localhost discovery, a private domain, and ROS's
    own log files in the run folder (``log_dir``), never in ``~/.ros/log``."""
    env = dict(os.environ if base is None else base)  # keeps LD_LIBRARY_PATH, or rclpy fails to import
    if log_dir is not None:
        env["ROS_LOG_DIR"] = str(log_dir)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(resources.files("pelea_py") / "fastdds_profile.xml"))
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    env["PYTHONUNBUFFERED"] = "1"
    return env


class PeleaNode(Node):
    """A node whose topics carry pelea payloads; bad input is logged and dropped.

    Only messages of this run's session are taken: a stray or forged message,
    even a well-formed one, cannot steer the session.
    """

    def __init__(self, name: str) -> None:
        # No parameter or type-description services: there is no ros2 CLI to call them, and each
        # service is one more entity the Python executor rebuilds its wait set with at every wake-up.
        super().__init__(
            name,
            start_parameter_services=False,
            parameter_overrides=[Parameter("start_type_description_service", value=False)],
        )
        self.session = self.declare_parameter("session", uuid.uuid4().hex[:8]).value
        self._seq = 0
        self._publishers_by_topic: dict[str, Any] = {}
        self.dropped = 0

    def param(self, name: str) -> Any:
        """A parameter, with the default and type :mod:`pelea_py.parameters` declares for this node."""
        return self.declare_parameter(name, parameters.default(self.get_name(), name)).value

    def publisher(self, topic: str):
        """The topic's publisher; nodes create theirs at start-up so that discovery is done before
        the first message (a writer created on first use loses its first messages to late readers)."""
        if topic not in self._publishers_by_topic:
            self._publishers_by_topic[topic] = self.create_publisher(String, topic, qos_for(topic))
        return self._publishers_by_topic[topic]

    def send(self, topic: str, payload: Any) -> None:
        self._seq += 1
        self.publisher(topic).publish(String(data=encode(payload, self.session, self._seq)))

    def listen(self, topic: str, handler: Callable[[Any], None]) -> None:
        expected = TOPICS[topic]

        def receive(message: String) -> None:
            try:
                envelope = decode(message.data, expected)
                if envelope.session != self.session:
                    raise MessageError(f"session '{envelope.session}' is not this run's '{self.session}'")
            except MessageError as error:
                self.dropped += 1
                self.get_logger().warning(f"dropped a message on {topic}: {error}")
                return
            try:
                handler(envelope.body)
            except Exception:  # one bad message must never stop the node
                self.dropped += 1
                self.get_logger().error(f"rejected a message on {topic}:\n{traceback.format_exc()}")

        self.create_subscription(String, topic, receive, qos_for(topic))


def spin(node: Node, period: float = 0.05) -> None:
    """Spin until shutdown, waking up regularly so SIGINT/SIGTERM are always seen."""
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=period)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # SIGTERM shut the context down while spin_once was waiting: a normal stop, not an error
    finally:
        with contextlib.suppress(Exception):  # the context may already be gone: nothing left to free
            executor.remove_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
        stop_children(grace=0.2)  # a planner call still running: it must not outlive the node


def run_node(factory: Callable[[], Node]) -> None:
    """Entry point of a node process: ``python -m pelea_py.nodes.X --ros-args --params-file F``."""
    rclpy.init(args=sys.argv)
    try:
        node = factory()
    except Exception as error:  # a node that cannot start says why, in one line
        print(f"{factory.__name__ if hasattr(factory, '__name__') else 'node'}: cannot start: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    spin(node)
