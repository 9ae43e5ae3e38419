"""Publishes garbage on every pelea and robot topic of a running session (run by the robustness tests).

Usage: python -m tests.garbage_publisher RUNS_DIR SECONDS
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import rclpy
from std_msgs.msg import String

from pelea_py.messages import TOPICS, ActionDispatch, Step, encode
from pelea_py.ros import qos_for


def garbage(topic: str, session: str) -> list[str]:
    kind = TOPICS[topic].__name__
    wrong_types = json.dumps({"v": 1, "type": kind, "session": session, "seq": 1, "body": {"x": [1, {"y": None}]}})
    return [
        "not json at all",
        '{"v": 1, "type": "' + kind + '", "sess',  # truncated
        json.dumps({"v": 99, "type": kind, "session": session, "seq": 1, "body": {}}),
        wrong_types,
        json.dumps([1, 2, 3]),
        "x" * (2 * 1024 * 1024),  # huge, over the size limit: refused unread
        "{" * 200000,  # deep nesting
        json.dumps({"v": 1, "type": kind, "session": session, "seq": 2, "body": {"pad": "y" * (1024 * 1024)}}),  # big
        encode(ActionDispatch("999:0", 999, 0, Step("fly-to-the-moon", ["nao"])), "another-session", 1),
    ]


def main() -> None:
    runs, seconds = Path(sys.argv[1]), float(sys.argv[2])
    session = json.loads((runs / "current-run.json").read_text())["session"]
    rclpy.init()
    node = rclpy.create_node("garbage_publisher")
    publishers = {t: node.create_publisher(String, t, qos_for(t)) for t in TOPICS}
    unknown_action = encode(ActionDispatch("999:0", 999, 0, Step("fly-to-the-moon", ["nao"])), session, 1)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        for topic, publisher in publishers.items():
            for text in garbage(topic, session):
                publisher.publish(String(data=text))
        publishers["/pelea/action_dispatch"].publish(String(data=unknown_action))  # right session, no such action
        rclpy.spin_once(node, timeout_sec=0.2)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
