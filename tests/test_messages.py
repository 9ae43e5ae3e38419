"""Message encoding: a round trip keeps every field; anything malformed is refused with a reason."""

from __future__ import annotations

import json

import pytest

from pelea_py.messages import (
    MAX_BYTES,
    TOPICS,
    ActionResult,
    FluentValue,
    MessageError,
    Plan,
    StateSnapshot,
    Step,
    decode,
    encode,
    snapshot_of,
    state_of,
)
from pelea_py.state import WorldState

PLAN = Plan(3, 3, "solved", [Step("greet-patient", ["nao", "p1"])], "enhsp-opt", 0.25, "initial plan")


def test_round_trip_keeps_every_field_and_the_envelope():
    envelope = decode(encode(PLAN, "s1", 7), Plan)
    assert envelope.body == PLAN
    assert (envelope.session, envelope.seq) == ("s1", 7)


def test_optional_nested_payloads_round_trip():
    result = ActionResult("3:0", 3, 0, Step("a", []), "succeeded", "", StateSnapshot([["at", "p1", "gym"]], [FluentValue(["c"], 2.0)]))
    assert decode(encode(result, "s", 1), ActionResult).body == result
    bare = ActionResult("3:0", 3, 0, Step("a", []), "failed")
    assert decode(encode(bare, "s", 1), ActionResult).body.sensed is None


def test_world_state_converts_both_ways():
    state = WorldState(frozenset({("at", "p1", "gym"), ("can-continue",)}), {("pose-counter",): 2.0})
    assert state_of(snapshot_of(state)) == state


def _envelope(**changes) -> str:
    data = json.loads(encode(PLAN, "s", 1))
    data.update(changes)
    return json.dumps(data)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("not json at all", "not JSON"),
        ('{"v": 1, "type": "Plan"', "not JSON"),
        ("[1, 2, 3]", "not a pelea envelope"),
        (_envelope(v=2), "schema version 2"),
        (_envelope(type="Status"), "type 'Status' where Plan was expected"),
        (_envelope(seq="seven"), "integer 'seq'"),
        (_envelope(body={"plan_id": "x"}), "body.plan_id: expected int, got str"),
        (_envelope(body={**json.loads(encode(PLAN, "s", 1))["body"], "steps": "greet"}), "body.steps: expected a list"),
        (_envelope(body={**json.loads(encode(PLAN, "s", 1))["body"], "extra": 1}), "unknown field(s) extra"),
        (_envelope(body={"plan_id": 1}), "missing field 'request_id'"),
        (_envelope(body={**json.loads(encode(PLAN, "s", 1))["body"], "plan_id": True}), "expected int, got bool"),
        ("[" * 100000, "not JSON"),
    ],
)
def test_malformed_messages_are_refused_with_the_reason(text, reason):
    with pytest.raises(MessageError, match=None) as caught:
        decode(text, Plan)
    assert reason in str(caught.value)


def test_huge_payloads_are_refused_before_parsing():
    with pytest.raises(MessageError, match="exceeds"):
        decode(" " * (MAX_BYTES + 1), Plan)


def test_every_topic_has_a_payload_type():
    assert all(topic.startswith(("/pelea/", "/robot/")) for topic in TOPICS)
    assert TOPICS["/pelea/plan"] is Plan
