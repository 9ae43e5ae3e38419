"""``--inject-after`` targets, without DDS: parsing, matching by arguments and occurrence."""

from __future__ import annotations

import pytest

from pelea_py.app.injection import Injector, StepPattern, parse_injections


def test_a_target_is_a_name_maybe_arguments_maybe_an_occurrence():
    assert StepPattern.parse("correct-pose") == StepPattern("correct-pose")
    assert StepPattern.parse("correct-pose nao e1 p1#2") == StepPattern("correct-pose", ("nao", "e1", "p1"), 2)
    with pytest.raises(ValueError, match="whole number from 1"):
        StepPattern.parse("correct-pose#x")
    with pytest.raises(ValueError, match="give an action"):
        StepPattern.parse("   ")


def test_the_event_comes_after_the_nth_matching_dispatch_only():
    (injection,) = parse_injections([["say-goodbye#2", "child-upset ben"]])
    injector = Injector([injection])
    assert injector.dispatched("say-goodbye", ["ana", "nao"]) == []
    assert injector.dispatched("end-play", ["ben"]) == []
    assert injector.dispatched("say-goodbye", ["ben", "nao"]) == [injection.event]
    assert injector.pending == [] and injector.dispatched("say-goodbye", ["ben", "nao"]) == []


def test_arguments_must_match_when_given_and_the_first_plan_is_checked():
    (injection,) = parse_injections([["lead-activity ben nao drums", "child-upset ben"]])
    injector = Injector([injection])
    assert injector.unmatched_by([("lead-activity", ["ana", "nao", "dance"])]) == [injection]
    assert injector.unmatched_by([("lead-activity", ["ben", "nao", "drums"])]) == []
    assert injector.dispatched("lead-activity", ["ana", "nao", "dance"]) == []
    assert injector.dispatched("lead-activity", ["ben", "nao", "drums"]) == [injection.event]
