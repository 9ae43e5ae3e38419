"""A node restarted after a kill still refuses what it took before: the numbers of its senders are kept.

Execution, highToLow and lowToHigh keep no memory of their own; without these numbers a message
replayed to a freshly restarted one, before the latched copy reaches it, would be taken as new.
The node is a real rclpy node; its subscription callback is fed sealed messages directly.
"""

from __future__ import annotations

import pytest
import rclpy
from std_msgs.msg import String

from pelea_py.core.payloads import Status
from pelea_py.ros.envelope import SessionWire
from pelea_py.ros.node import PeleaNode, ros_environment
from pelea_py.ros.seal import make_secret, read_secret

SESSION = "20261213-restart-test"


class Reader(PeleaNode):
    """A node like execution: it takes statuses, and (if asked) remembers only its senders' numbers."""

    def __init__(self, remember: bool) -> None:
        super().__init__("execution")
        if remember:
            self.remember_senders()
        self.taken: list[int] = []
        self.listen("/pelea/status", lambda status: self.taken.append(status.next_index))

    def hear(self, text: str) -> None:
        (subscription,) = self.subscriptions
        subscription.callback(String(data=text))


@pytest.fixture()
def ros(tmp_path, monkeypatch):
    for name, value in ros_environment(173).items():  # localhost only, a private domain
        monkeypatch.setenv(name, value)
    make_secret(tmp_path)
    args = ["--ros-args", "-p", f"session:={SESSION}", "-p", f"secret_file:={tmp_path / 'secret'}",
            "-p", f"memory_dir:={tmp_path / 'memory'}"]
    rclpy.init(args=args)
    yield SessionWire(SESSION, read_secret(tmp_path / "secret"), "monitoring")
    rclpy.try_shutdown()


def _statuses(wire: SessionWire, count: int) -> list[str]:
    return [wire.encode("/pelea/status", Status("executing", 1, index, 0)) for index in range(count)]


def test_a_restarted_reader_refuses_an_old_message_and_takes_the_latest_once_more(ros):
    sent = _statuses(ros, 4)
    before = Reader(remember=True)
    for text in sent[:3]:
        before.hear(text)
    assert before.taken == [0, 1, 2]
    before.destroy_node()  # killed: nothing but what it kept survives

    after = Reader(remember=True)
    after.hear(sent[1])  # an old one, replayed before the latched copy came
    after.hear(sent[2])  # the latched copy: taken once more
    after.hear(sent[3])
    assert after.taken == [2, 3]
    assert after.rejections.by_topic == {"/pelea/status": 1}
    after.destroy_node()


def test_without_its_senders_numbers_a_restarted_reader_would_take_the_replay(ros):
    sent = _statuses(ros, 3)
    fresh = Reader(remember=False)
    fresh.hear(sent[1])
    assert fresh.taken == [1]  # what the kept numbers prevent
    fresh.destroy_node()


def test_a_dead_senders_last_message_replayed_to_a_restarted_reader_is_refused(ros, tmp_path):
    """A dead monitoring's last status, replayed to a restarted execution, was taken: it dispatched old
    step 1:5 as new while the session was at step 9. Only the latest monitoring's latched copy can come
    again from DDS; the earlier monitoring died with its copies."""
    secret = read_secret(tmp_path / "secret")
    old_monitoring = ros
    old = _statuses(old_monitoring, 6)  # steps 0..5, then monitoring is killed and restarted
    new_monitoring = SessionWire(SESSION, secret, "monitoring")
    new = [new_monitoring.encode("/pelea/status", Status("executing", 1, index, 0)) for index in range(6, 10)]
    before = Reader(remember=True)
    for text in old + new:
        before.hear(text)
    before.destroy_node()  # execution killed in turn

    after = Reader(remember=True)
    after.hear(old[-1])  # the dead monitoring's last status, replayed
    after.hear(new[-1])  # the living monitoring's latched copy
    assert after.taken == [9]
    assert after.rejections.by_topic == {"/pelea/status": 1}
    after.destroy_node()
