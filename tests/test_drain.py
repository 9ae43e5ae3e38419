"""The end of a run waits for what a flood held back from the trace, and only for a flood (see
``pelea_py.app.session.drained`` and ``pelea_py.core.flood``)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from pelea_py.app.session import REDELIVERY, drained
from pelea_py.core.flood import FLOOD_RATE, FloodGauge
from pelea_py.core.payloads import Status
from pelea_py.ros.envelope import SessionWire

SESSION = "20261225-drain-test"
SECRET = b"s" * 32


def observer(heard: float, flood_ended: float | None) -> SimpleNamespace:
    return SimpleNamespace(last_heard=heard, flood=SimpleNamespace(last=flood_ended))


def test_a_run_no_flood_came_to_ends_once_quiet():
    assert drained(observer(heard=100.0, flood_ended=None), quiet=0.3, now=100.4)
    assert not drained(observer(heard=100.0, flood_ended=None), quiet=0.3, now=100.1)


def test_after_a_flood_the_run_waits_for_writers_to_offer_again_what_the_trace_refused():
    flooded = observer(heard=100.0, flood_ended=100.0)
    assert not drained(flooded, quiet=0.3, now=100.4)  # quiet, but a refused sample may still hold a writer back
    assert not drained(flooded, quiet=0.3, now=100.0 + REDELIVERY - 0.1)
    assert drained(flooded, quiet=0.3, now=100.0 + REDELIVERY)


def test_messages_of_the_session_still_coming_keep_the_drain_going():
    assert not drained(observer(heard=110.0, flood_ended=100.0), quiet=0.3, now=110.1)


def test_a_neighbouring_runs_traffic_is_no_flood():
    gauge = FloodGauge()
    for tick in range(600):  # ten minutes of another run's 50 messages a second
        for number in range(50):
            gauge.heard(tick + number / 50)
    assert gauge.last is None


def test_a_flood_lasts_until_its_last_message_tail_included():
    gauge = FloodGauge()
    messages = [i / 2000 for i in range(20_000)]  # 2000 a second for 10 s
    for moment in messages:
        gauge.heard(moment)
    assert gauge.last == messages[-1]
    gauge.heard(30.0)  # a neighbour's message later on: the flood is over and stays so
    assert gauge.last == messages[-1]


def test_the_rate_of_a_flood_is_a_second_full():
    gauge = FloodGauge()
    for number in range(FLOOD_RATE - 1):
        gauge.heard(number / FLOOD_RATE)
    assert gauge.last is None
    gauge.heard(0.999)
    assert gauge.last == 0.999


def test_a_flood_ending_early_in_a_second_ends_with_its_last_message():
    gauge = FloodGauge()
    messages = [i / 2000 for i in range(20_200)]  # 10.1 s: its last second holds only 200 of them
    for moment in messages:
        gauge.heard(moment)
    assert gauge.last == messages[-1]


@pytest.fixture()
def observer_node(tmp_path, monkeypatch):
    """The launcher's own node (the run's trace), fed messages directly: a real rclpy node, no session."""
    import rclpy

    from pelea_py.app.observer import Observer
    from pelea_py.ros.node import ros_environment

    for name, value in ros_environment(174).items():  # localhost only, a private domain
        monkeypatch.setenv(name, value)
    rclpy.init()
    node = Observer(tmp_path / "trace.jsonl", SESSION, SECRET, echo=lambda _line: None)
    yield node
    node.destroy_node()
    rclpy.try_shutdown()


def _hear(node, topic: str, text: str) -> None:
    from std_msgs.msg import String

    next(s for s in node.subscriptions if s.topic_name == topic).callback(String(data=text))


def test_a_neighbours_messages_keep_no_run_waiting_and_a_strangers_flood_does(observer_node):
    neighbour = SessionWire("20261225-the-room-next-door", b"n" * 32, "monitoring")
    own = SessionWire(SESSION, SECRET, "monitoring")
    before = observer_node.last_heard
    for index in range(50):  # another run's statuses: set aside, never the session's quiet broken
        _hear(observer_node, "/pelea/status", neighbour.encode("/pelea/status", Status("executing", 1, index, 0)))
    assert observer_node.last_heard == before and observer_node.flood.last is None
    _hear(observer_node, "/pelea/status", own.encode("/pelea/status", Status("executing", 1, 0, 0)))
    assert observer_node.last_heard > before  # the session's own message
    for _ in range(FLOOD_RATE):  # garbage as fast as it comes: a flood
        _hear(observer_node, "/pelea/status", "not a message")
    assert observer_node.flood.last is not None
