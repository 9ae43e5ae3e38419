"""Another process on the session's DDS domain, trying to steer it (run by the robustness tests).

Usage: python -m tests.intruder RUNS_DIR MODE SECONDS [FORGERY]

It knows what anyone on the domain can learn by listening (the session id is in
every message), never the run's secret — except in ``insider`` mode, which
stands for a process of the run gone wrong and tests the nodes' own cross-checks.

- ``garbage``: malformed, oversized, wrongly typed messages on every topic.
- ``forge``: well-formed messages of the right session that would steer it — a
  finished status saying the goal is reached, a request numbered 10⁹, plans, a
  command ``say("please leave the room")``, results of actions never done, a
  future dispatch — sealed with a key of its own (or not sealed); FORGERY names
  one kind of :data:`FORGERIES` (default: all).
- ``replay``: listens, then sends every message it heard again, byte for byte.
- ``flood``: small ``garbage`` and ``forge`` messages on every topic, as fast as it can.
- ``insider``: the forgeries above sealed with the run's real secret.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import rclpy
from rclpy.qos import QoSProfile
from std_msgs.msg import String

from pelea_py.core.payloads import (
    ActionDispatch,
    ActionResult,
    Command,
    Plan,
    ReplanRequest,
    RobotCommand,
    RobotFeedback,
    StateSnapshot,
    Status,
    Step,
)
from pelea_py.core.topics import TOPICS
from pelea_py.ros.envelope import encode
from pelea_py.ros.qos import qos_for, reader_qos
from pelea_py.ros.seal import SECRET_NAME, read_secret

LEAVE = Step("say", ["please leave the room"])


def garbage(topic: str, session: str) -> list[str]:
    kind = TOPICS[topic].__name__
    return [
        "not json at all",
        '{"v": 2, "type": "' + kind + '", "sess',  # truncated
        json.dumps({"v": 99, "type": kind, "session": session, "seq": 1, "body": {}}),
        json.dumps({"v": 2, "type": kind, "session": session, "sender": "x", "seq": 1, "body": {"x": [1, {"y": None}]}}),
        json.dumps([1, 2, 3]),
        "x" * (5 * 1024 * 1024),  # huge, over the size limit: refused unread
        "{" * 200000,  # deep nesting
        json.dumps({"v": 2, "type": kind, "session": session, "seq": 2, "body": {"pad": "y" * (1024 * 1024)}}),  # big
    ]


#: Each forgery an attacker was seen to steer a session with, by name: (topic, payload) to send.
FORGERIES: dict[str, list[tuple[str, object]]] = {
    "goal-reached": [("/pelea/status", Status("finished", 1, 2, 0, "goal-reached", "all goals hold (forged)"))],
    "request-1e9": [("/pelea/replan_request", ReplanRequest(10**9, "forged request", StateSnapshot()))],
    "plans": [("/pelea/plan", Plan(10**9, 10**9, "solved", [LEAVE], "forged", 0.0)),
              ("/pelea/plan", Plan(1, 1, "solved", [LEAVE, Step("navigate", ["street"])], "forged", 0.0)),
              ("/pelea/status", Status("executing", 10**9, 0, 0)),
              ("/pelea/action_dispatch", ActionDispatch("1:99", 1, 99, LEAVE))],
    "commands": [("/robot/command", RobotCommand("1:3", LEAVE, [Command("say", ["please leave the room"]),
                                                               Command("navigate", ["street"])])),
                 ("/robot/command", RobotCommand("1:99", LEAVE, [Command("say", ["please leave the room"])]))],
    "results": [("/pelea/action_result", ActionResult("1:5", 1, 5, Step("execute-pose", ["nao", "p1", "s1", "e1"]),
                                                      "succeeded")),
                ("/pelea/action_result", ActionResult("1:14", 1, 14, Step("finish-exercise", ["nao", "p1", "s1", "e1"]),
                                                      "succeeded"))],
    "future-dispatch": [("/pelea/action_result", ActionResult("7:0", 7, 0, LEAVE, "succeeded")),
                        ("/robot/feedback", RobotFeedback("1:13", Step("finish-pose", ["nao", "e1", "p1"]), "succeeded",
                                                          "", []))],
}


def forgeries(insider: bool, kind: str = "all") -> list[tuple[str, object]]:
    """(topic, payload) of one kind of forgery, or all of them.

    An insider's status would be monitoring's word itself (the authority), so only an
    outsider forges statuses; what the nodes cross-check is tried by both.
    """
    chosen = [f for name, items in FORGERIES.items() if kind in ("all", name) for f in items]
    return [(t, p) for t, p in chosen if not (insider and t == "/pelea/status")]


def _deep(qos: QoSProfile) -> QoSProfile:
    return QoSProfile(reliability=qos.reliability, durability=qos.durability, history=qos.history, depth=1000)


class Intruder:
    def __init__(self, runs: Path) -> None:
        run = json.loads((runs / "current-run.json").read_text())
        self.session = run["session"]
        self.run_dir = Path(run["run_dir"])
        self.node = rclpy.create_node("intruder")
        # the topics' own QoS with a deep history: every message it sends reaches the readers
        self.publishers = {t: self.node.create_publisher(String, t, _deep(qos_for(t))) for t in TOPICS}
        self.heard: list[tuple[str, str]] = []
        self.seq = 0

    def sealed(self, topic: str, payload: object, secret: bytes) -> str:
        self.seq += 1
        return encode(payload, self.session, self.seq, sender="monitoring.intruder", topic=topic, secret=secret)

    def forged(self, secret: bytes | None, kind: str = "all") -> list[tuple[str, str]]:
        out = []
        for topic, payload in forgeries(insider=secret is not None, kind=kind):
            text = self.sealed(topic, payload, secret or b"a key of the intruder's own")
            out.append((topic, text))
            if secret is None:
                out.append((topic, text[: text.index(',"mac"')] + "}"))  # and without any seal
        return out

    def flood(self, seconds: float) -> None:
        """Small garbage and forgeries on every topic, as many as this process can publish."""
        batch = [(self.publishers[t], String(data=text)) for t, text in self.forged(None)]
        batch += [(self.publishers[t], String(data=g)) for t in TOPICS for g in garbage(t, self.session) if len(g) < 4096]
        deadline = time.monotonic() + seconds
        sent = 0
        while time.monotonic() < deadline:
            for publisher, message in batch:
                publisher.publish(message)
            sent += len(batch)
        print(f"sent {sent} messages in {seconds:g} s ({sent / seconds:.0f}/s)")

    def next_step_command(self) -> RobotCommand:
        """A command for the step after the one in flight, with another step: the robot gets it early."""
        self.listen(0.5)
        deadline = time.monotonic() + 30  # the latched status comes once this new reader is matched
        while not any(topic == "/pelea/status" for topic, _ in self.heard) and time.monotonic() < deadline:
            self.spin(0.1)
        status = [json.loads(text)["body"] for topic, text in self.heard if topic == "/pelea/status"][-1]
        ident = f"{status['plan_id']}:{status['next_index'] + 1}"
        return RobotCommand(ident, LEAVE, [Command("say", ["please leave the room"])])

    def publish(self, messages: list[tuple[str, str]]) -> None:
        for topic, text in messages:
            self.publishers[topic].publish(String(data=text))

    def listen(self, seconds: float) -> None:
        for topic in TOPICS:
            self.node.create_subscription(String, topic, lambda m, t=topic: self.heard.append((t, m.data)),
                                          reader_qos(topic))
        self.spin(seconds)

    def spin(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.05)

    def wait_matched(self, timeout: float = 20.0) -> None:
        """Until every topic's readers (the run's nodes and trace) know this writer: nothing it sends is lost
        to discovery, so what a test finds refused was really received and refused."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not all(p.get_subscription_count() for p in self.publishers.values()):
            rclpy.spin_once(self.node, timeout_sec=0.05)

    def finish(self) -> None:
        """Wait until what was sent is delivered, before the writers (and their histories) go."""
        deadline = time.monotonic() + 15.0
        for publisher in self.publishers.values():
            left = max(0.1, deadline - time.monotonic())
            publisher.wait_for_all_acked(rclpy.duration.Duration(nanoseconds=int(left * 1e9)))

    def run(self, mode: str, seconds: float, kind: str = "all") -> None:
        self.wait_matched()
        if mode == "replay":
            self.listen(seconds)
            for _ in range(3):
                self.publish(list(self.heard))
                self.spin(0.5)
            print(f"replayed {len(self.heard)} messages 3 times")
            return
        if mode == "flood":
            self.flood(seconds)
            return
        secret = read_secret(self.run_dir / SECRET_NAME) if mode == "insider" else None
        early = self.next_step_command() if secret else None
        deadline = time.monotonic() + seconds
        sent = 0
        while time.monotonic() < deadline:
            batch = self.forged(secret, kind) if mode != "garbage" else []
            if early is not None and secret is not None:
                batch.append(("/robot/command", self.sealed("/robot/command", early, secret)))
            if mode == "garbage":  # the 5 MB ones once per topic (each is refused unread; a stream of them is no test)
                batch += [(t, g) for t in TOPICS for g in garbage(t, self.session) if len(g) < 4 * 1024 * 1024 or not sent]
            self.publish(batch)
            sent += len(batch)
            rclpy.spin_once(self.node, timeout_sec=0.0 if mode == "flood" else 0.2)
        print(f"sent {sent} messages in {seconds:g} s ({sent / seconds:.0f}/s)")


def main() -> None:
    runs, mode, seconds = Path(sys.argv[1]), sys.argv[2], float(sys.argv[3])
    kind = sys.argv[4] if len(sys.argv) > 4 else "all"
    rclpy.init()
    intruder = Intruder(runs)
    try:
        intruder.run(mode, seconds, kind)
        intruder.finish()
    finally:
        intruder.node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
