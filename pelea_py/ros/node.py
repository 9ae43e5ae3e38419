"""What every pelea node shares: sealed topics that never crash a node, memory, the spin loop, the environment.

The pitfalls this module exists for (docs/performance.md says how they were
found): an executor with no timer can ignore SIGTERM, so nodes spin with
``spin_once`` and a timeout; a malformed message must be logged and dropped,
never raised; discovery must stay on this machine.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
import traceback
from collections.abc import Callable, Iterable
from importlib import resources
from pathlib import Path
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import String

from pelea_py.core.codec import MessageError
from pelea_py.core.outgoing import Outgoing
from pelea_py.core.topics import KEPT_TOPICS, TOPICS, ros_name
from pelea_py.ros import parameters
from pelea_py.ros.envelope import SessionWire
from pelea_py.ros.heartbeats import LinkFollower
from pelea_py.ros.memory import NodeMemory
from pelea_py.ros.node_log import NodeLog
from pelea_py.ros.processes import ExitGuard, launcher_pid, stop_children
from pelea_py.ros.qos import qos_for, reader_qos
from pelea_py.ros.seal import read_secret

REPLAY_KEY = "replay_guard"


class Rejections:
    """Refused messages, counted per topic, logged briefly: a flood must not become a flood of log lines.

    The first few of a topic are logged with their reason, then one line per thousand.
    """

    SHOWN = 5
    EVERY = 1000

    def __init__(self, log: Callable[[str], None]) -> None:
        self.log = log
        self.by_topic: dict[str, int] = {}

    @property
    def total(self) -> int:
        return sum(self.by_topic.values())

    def count(self, topic: str, reason: str) -> None:
        number = self.by_topic.get(topic, 0) + 1
        self.by_topic[topic] = number
        if number <= self.SHOWN:
            self.log(f"rejected a message on {topic}: {reason[:300]}")
        elif number % self.EVERY == 0:
            self.log(f"rejected {number} messages on {topic} so far (last: {reason[:200]})")


def ros_environment(domain_id: int, base: dict[str, str] | None = None, log_dir: Path | None = None,
                    peer: str = "") -> dict[str, str]:
    """The environment every pelea process runs in: localhost discovery (and the other host of a split
    run, ``peer``, only), a private domain, and ROS's own log files in the run folder (``log_dir``),
    never in ``~/.ros/log``."""
    env = dict(os.environ if base is None else base)  # keeps LD_LIBRARY_PATH, or rclpy fails to import
    if log_dir is not None:
        env["ROS_LOG_DIR"] = str(log_dir)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    if peer:
        env["ROS_STATIC_PEERS"] = peer
    else:
        env.pop("ROS_STATIC_PEERS", None)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    profile = "fastdds_split_profile.xml" if peer else "fastdds_profile.xml"
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(resources.files("pelea_py.ros") / profile))
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    env["PYTHONUNBUFFERED"] = "1"
    return env


class PeleaNode(Node):
    """A node whose topics carry this run's sealed payloads; anything else is logged briefly and dropped.

    A message is taken only if it carries the run's session, is sealed with the run's secret
    (:mod:`pelea_py.auth`, the file named by the ``secret_file`` parameter) and is newer than
    the last one of its sender on its topic: a stranger's, forged or replayed message, even a
    well-formed one, never reaches a handler.
    """

    def __init__(self, name: str) -> None:
        # No parameter or type-description services: there is no ros2 CLI to call them, and each
        # service is one more entity for the executor to wait on.
        # No /rosout either: nobody reads it, and each log line became one more DDS message on the
        # way of the line that logged it (the node's log file keeps every line).
        super().__init__(
            name,
            enable_rosout=False,
            start_parameter_services=False,
            parameter_overrides=[Parameter("start_type_description_service", value=False)],
        )
        session = self.declare_parameter("session", "").value
        secret_file = self.declare_parameter("secret_file", "").value
        if not session or not secret_file:
            raise ValueError("a pelea node needs the run's 'session' and 'secret_file' parameters (pelea run sets them)")
        self.wire = SessionWire(session, read_secret(secret_file), name)
        self.session = session
        self._publishers_by_topic: dict[str, Any] = {}
        self.log = NodeLog(self.get_logger().name)  # rclpy's own logger is slow (see node_log)
        self.rejections = Rejections(self.log.warning)
        self.keeps_senders = False  # see remember_senders
        self.memory = NodeMemory("", name)  # nothing kept until node_memory()
        other_side = self.param("link_other_side")  # a split run: its clock stops while that side is silent
        self.link = LinkFollower(self, self.wire, other_side, self.log.warning) if other_side else None

    def session_time(self) -> float:
        """The clock of the node's decisions: monotonic, but stopped while a split run's link is lost."""
        return self.link.session_time() if self.link is not None else time.monotonic()

    @property
    def dropped(self) -> int:
        return self.rejections.total

    def node_memory(self) -> NodeMemory:
        """This node's memory (``memory_dir`` parameter); what it keeps includes the replay guard."""
        self.memory = NodeMemory(self.param("memory_dir"), self.get_name())
        self.memory.claim()
        return self.memory

    def remember_senders(self) -> None:
        """For a node with no memory of its own: keep the numbers taken from each sender on the latched
        and re-delivered topics (the ones a new reader is handed again), before the message is acted
        on. Restarted, the node refuses an older message replayed to it and takes the last one it took
        of each topic once more (what DDS hands a new reader) — as the nodes that keep a memory do.
        One short line appended per message taken."""
        self.node_memory()
        self.recall_memory()
        self.keeps_senders = True

    def destroy_node(self) -> None:
        self.memory.close()
        super().destroy_node()

    def keep_memory(self, changes: dict[str, Any], drop: Iterable[str] = ()) -> None:
        """Keep the entries in ``changes`` (and forget those in ``drop``) with the numbers already
        taken from each sender: restarted, the node still refuses a message it took before (a
        replay to a new reader)."""
        self.memory.keep({**changes, REPLAY_KEY: self.wire.guard.state()}, drop)

    def recall_memory(self) -> dict[str, Any] | None:
        data = self.memory.recall()
        if data is not None:
            self.wire.guard.restore(data.pop(REPLAY_KEY, {}))
        return data

    def param(self, name: str) -> Any:
        """A parameter, with the default and type :mod:`pelea_py.parameters` declares for this node."""
        return self.declare_parameter(name, parameters.default(self.get_name(), name)).value

    def publisher(self, topic: str):
        """The topic's publisher; nodes create theirs at start-up so that discovery is done before
        the first message (a writer created on first use loses its first messages to late readers)."""
        if topic not in self._publishers_by_topic:
            self._publishers_by_topic[topic] = self.create_publisher(String, ros_name(topic), qos_for(topic))
        return self._publishers_by_topic[topic]

    def send(self, topic: str, payload: Any, again: bool = False) -> None:
        """Publish ``payload``; ``again``: once more, because a reader may have missed it."""
        self.publisher(topic).publish(String(data=self.wire.encode(topic, payload, again)))

    def emit(self, messages: list[Outgoing], keep: dict[str, Any] | None = None, drop: Iterable[str] = ()) -> None:
        """Publish a decisions class's messages in order; ``keep`` (and ``drop``): memory entries kept
        (and forgotten) first, so that a restart resumes from what others were told."""
        if keep is not None or drop:
            self.keep_memory(keep or {}, drop)
        for message in messages:
            body = message.body()
            if body is not None:
                self.send(message.topic, body, again=message.again)

    def listen(self, topic: str, handler: Callable[[Any], None]) -> None:
        expected = TOPICS[topic]

        def receive(message: String) -> None:
            try:
                envelope = self.wire.decode(topic, message.data, expected)
            except MessageError as error:
                self.rejections.count(topic, str(error))
                return
            if self.keeps_senders and topic in KEPT_TOPICS:
                try:  # before acting on it: restarted, this node refuses it if replayed
                    self.keep_memory({})
                except OSError as error:  # a full disk must not stop the session: only that protection
                    self.log.warning(f"could not keep which messages it took: {error}", once=True)
            try:
                handler(envelope.body)
            except Exception:  # one bad message must never stop the node
                self.rejections.count(topic, f"its handler failed:\n{traceback.format_exc(limit=4)}")

        self.create_subscription(String, ros_name(topic), receive, reader_qos(topic))


def spin(node: Node, period: float = 0.05) -> None:
    """Spin until shutdown, waking up regularly so SIGINT/SIGTERM are always seen."""
    executor = EventsExecutor()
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
    """Entry point of a node process: ``python -m pelea_py.ros.nodes.X --ros-args --params-file F``."""
    rclpy.init(args=sys.argv)
    # From here on the process ends if its launcher is gone or stopping takes too long — also while
    # the node is still being made (reading the task takes a second or two).
    ExitGuard(launcher_pid(), stopping=lambda: not rclpy.ok(), request_stop=rclpy.try_shutdown).start()
    try:
        node = factory()
    except Exception as error:  # a node that cannot start says why, in one line
        print(f"{factory.__name__ if hasattr(factory, '__name__') else 'node'}: cannot start: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    spin(node)
