"""Which node has stopped hearing, from the session's messages alone (no DDS)."""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.stall import RESTART_GRACE, StallWatch

SENDERS = {topics.PLAN: "decision_support.1", topics.STATUS: "monitoring.2", topics.ACTION_DISPATCH: "execution.3",
           topics.ROBOT_COMMAND: "high_to_low.4", topics.ACTION_RESULT: "low_to_high.5",
           topics.REPLAN_REQUEST: "monitoring.2"}


class Watch(StallWatch):
    """Messages as the session's own nodes send them, monitoring's first request already heard."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.heard(topics.REPLAN_REQUEST, {"request_id": 1}, 0.0)

    def heard(self, topic: str, body: dict, now: float, sender: str = "") -> None:
        super().heard(topic, body, now, sender or SENDERS[topic])

PLAN = {"plan_id": 1, "request_id": 1, "status": "solved", "steps": [{"name": "greet", "args": []}] * 3}


def _status(plan: int, index: int, phase: str = "executing") -> dict:
    return {"phase": phase, "plan_id": plan, "next_index": index, "replans": 0}


def _named(watch: StallWatch, now: float) -> tuple[str, str] | None:
    found = watch.check(now)
    return (found[0].node, found[0].topic) if found else None


def test_a_plan_monitoring_never_adopts_names_monitoring_and_the_plan_topic():
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, PLAN, 10.0)
    assert watch.check(14.9) is None
    assert _named(watch, 15.0) == ("monitoring", topics.PLAN)
    stall, waited = watch.check(16.0)
    assert stall.line(waited) == "monitoring has not acted on plan 1 (on /pelea/plan) for 6.0 s"


def test_each_hop_answered_in_time_says_nothing():
    watch = Watch(stall_after=5.0)
    hops = [(topics.PLAN, PLAN), (topics.STATUS, _status(1, 0)),
            (topics.ACTION_DISPATCH, {"dispatch_id": "1:0"}),
            (topics.ROBOT_COMMAND, {"dispatch_id": "1:0"}),
            (topics.ACTION_RESULT, {"dispatch_id": "1:0", "plan_id": 1, "index": 0}),
            (topics.STATUS, _status(1, 1))]
    for second, (topic, body) in enumerate(hops):
        watch.heard(topic, body, float(second))
    assert set(watch.pending) == {("authorized", "1:1")}  # the next step, just authorized
    watch.heard(topics.ACTION_DISPATCH, {"dispatch_id": "1:1"}, 7.0)
    watch.heard(topics.ACTION_RESULT, {"dispatch_id": "1:1", "plan_id": 1, "index": 1}, 7.5)  # a bookkeeping step
    assert _named(watch, 100.0) == ("monitoring", topics.ACTION_RESULT)  # its status never moved on


def test_an_authorization_execution_never_dispatches_names_execution():
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, PLAN, 0.0)
    watch.heard(topics.STATUS, _status(1, 0), 0.1)
    watch.heard(topics.STATUS, _status(1, 0), 3.0)  # announced again: the first time counts
    assert _named(watch, 5.1) == ("execution", topics.STATUS)


def test_a_dispatch_nobody_commands_names_high_to_low_and_a_replan_cancels_what_was_owed():
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, PLAN, 0.0)
    watch.heard(topics.STATUS, _status(1, 0), 0.0)
    watch.heard(topics.ACTION_DISPATCH, {"dispatch_id": "1:0"}, 0.0)
    assert _named(watch, 5.0) == ("high_to_low", topics.ACTION_DISPATCH)
    other = Watch(stall_after=5.0)
    other.heard(topics.PLAN, PLAN, 0.0)
    other.heard(topics.STATUS, _status(1, 0), 0.0)
    other.heard(topics.STATUS, _status(1, 0, phase="planning"), 1.0)  # an event: the step is authorized no more
    assert other.check(100.0) is None


def test_a_restarted_node_has_time_to_start_before_it_is_judged_again():
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, PLAN, 0.0)
    watch.heard(topics.STATUS, _status(1, 0), 0.0)
    watch.restarted("execution", 6.0)
    assert watch.check(6.0) is None  # what it owed is forgotten
    watch.heard(topics.STATUS, _status(1, 0), 7.0)  # monitoring announces again
    assert watch.check(6.0 + RESTART_GRACE + 4.9) is None
    assert _named(watch, 6.0 + RESTART_GRACE + 5.0) == ("execution", topics.STATUS)


def test_what_the_nodes_rightly_ignore_owes_nothing():
    """A plan answering no request of monitoring's, a status not sent by monitoring: no one is deaf for them."""
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, {**PLAN, "plan_id": 10**9, "request_id": 10**9}, 0.0)
    watch.heard(topics.STATUS, _status(1, 0), 0.0, sender="pelea_inject.9")
    watch.heard(topics.ACTION_DISPATCH, {"dispatch_id": "1:0"}, 0.0, sender="stranger.1")
    assert watch.check(100.0) is None


def test_an_answer_heard_before_its_cause_settles_it():
    """Topics reach the watch each on its own reader: under load a dispatch can be heard before the status
    that authorized it, a robot command before its dispatch. Neither owes anything then."""
    watch = Watch(stall_after=5.0)
    watch.heard(topics.PLAN, PLAN, 0.0)
    watch.heard(topics.ACTION_DISPATCH, {"dispatch_id": "1:0"}, 0.1)
    watch.heard(topics.ROBOT_COMMAND, {"dispatch_id": "1:0"}, 0.2)
    watch.heard(topics.STATUS, _status(1, 0), 0.3)  # its authorization, heard last
    watch.heard(topics.ACTION_DISPATCH, {"dispatch_id": "1:0"}, 0.4)  # the dispatch announced again
    assert watch.check(100.0) is None
