"""The end of a run waits for what a flood held back from the trace, and only for a flood (see
``pelea_py.app.session.drained`` and ``pelea_py.core.flood``)."""

from __future__ import annotations

from types import SimpleNamespace

from pelea_py.app.session import REDELIVERY, drained
from pelea_py.core.flood import FLOOD_RATE, FloodGauge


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
