"""The end of a run waits for what a flood held back from the trace (see ``pelea_py.app.session.drained``)."""

from __future__ import annotations

from types import SimpleNamespace

from pelea_py.app.session import REDELIVERY, drained


def observer(heard: float, stranger: float | None) -> SimpleNamespace:
    return SimpleNamespace(last_heard=heard, last_stranger=stranger)


def test_a_run_no_stranger_spoke_to_ends_once_quiet():
    assert drained(observer(heard=100.0, stranger=None), quiet=0.3, now=100.4)
    assert not drained(observer(heard=100.0, stranger=None), quiet=0.3, now=100.1)


def test_after_a_flood_the_run_waits_for_writers_to_offer_again_what_the_trace_refused():
    flooded = observer(heard=100.0, stranger=100.0)
    assert not drained(flooded, quiet=0.3, now=100.4)  # quiet, but a refused sample may still hold a writer back
    assert not drained(flooded, quiet=0.3, now=100.0 + REDELIVERY - 0.1)
    assert drained(flooded, quiet=0.3, now=100.0 + REDELIVERY)


def test_messages_of_the_session_still_coming_keep_the_drain_going():
    assert not drained(observer(heard=110.0, stranger=100.0), quiet=0.3, now=110.1)
