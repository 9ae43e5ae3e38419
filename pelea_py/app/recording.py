"""Every run also recorded as an MCAP file, the storage format of rosbag2, for the tools ROS users know.

The observer writes each message of the session, as it came on its topic, into
``session.mcap`` in the run folder, beside the JSONL trace pelea's own report reads:
``ros2 bag info``, Foxglove or PlotJuggler open it as they open any recording. The
session's topics carry ``std_msgs/msg/String`` (the sealed envelope, JSON), so the
recording does too, with the schema ROS tools decode it with. Only the session's own
messages are recorded: what the trace marks refused or another run's stays in the
trace alone, so a flood cannot fill the recording. On a ROS 2 robot (``--robot``), the
robot's typed sensor topics are recorded too, each with its own type and definition
(a ``pelea_skills/msg/IdsList``, a ``sensor_msgs/msg/BatteryState``), so a tool plots them.
"""

from __future__ import annotations

from pathlib import Path
from typing import IO, Any

from mcap.writer import CompressionType
from mcap_ros2.writer import Writer

RECORDING_NAME = "session.mcap"
STRING_TYPE = "std_msgs/msg/String"
STRING_DEFINITION = "string data"


class Recording:
    """An MCAP file written as the session goes; :meth:`close` writes its index (a reader copes without)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.stream: IO[bytes] = open(path, "wb")
        # Small chunks: a run killed without close() still leaves its messages readable, chunk by chunk.
        self.writer = Writer(self.stream, chunk_size=64 * 1024, compression=CompressionType.ZSTD)
        self.schema = self.writer.register_msgdef(STRING_TYPE, STRING_DEFINITION)
        self.typed: dict[str, Any] = {}  # a robot's message type -> its schema in this file
        self.closed = False

    def write(self, topic: str, text: str, received_ns: int, sent_ns: int | None = None) -> None:
        """One message of the session: received (log time) and sent (publish time, the envelope's) in ns."""
        self.writer.write_message(topic, self.schema, {"data": text}, log_time=received_ns,
                                  publish_time=sent_ns if sent_ns is not None else received_ns)

    def add_type(self, type_name: str, definition: str) -> None:
        """A ROS 2 message type this file will hold, with its ``ros2msg`` definition."""
        if type_name not in self.typed:
            self.typed[type_name] = self.writer.register_msgdef(type_name, definition)

    def write_typed(self, topic: str, type_name: str, message: dict[str, Any], received_ns: int) -> None:
        """One message of a robot's typed topic (as plain data, fields by name), of a type added before."""
        self.writer.write_message(topic, self.typed[type_name], message, log_time=received_ns, publish_time=received_ns)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            try:
                self.writer.finish()
            finally:
                self.stream.close()
