"""Message encoding: a round trip keeps every field; anything malformed is refused with a reason."""

from __future__ import annotations

import json
from dataclasses import asdict

import pytest

from pelea_py.core.codec import MAX_BYTES, MessageError, to_plain
from pelea_py.core.payloads import (
    ActionDispatch,
    ActionResult,
    Command,
    ExpectedState,
    FluentValue,
    Plan,
    Reading,
    ReplanRequest,
    RobotCommand,
    RobotEvent,
    RobotFeedback,
    SensorReadings,
    StateSnapshot,
    Status,
    Step,
    dispatch_id,
    dispatch_parts,
    snapshot_of,
    state_of,
)
from pelea_py.core.state import WorldState
from pelea_py.core.topics import TOPICS
from pelea_py.ros.envelope import SessionWire, decode, encode

PLAN = Plan(3, 3, "solved", [Step("greet-patient", ["nao", "p1"])], "enhsp-opt", 0.25, "initial plan")
SECRET = bytes(range(32))


def _sealed(payload, session: str = "s", seq: int = 1, topic: str = "/pelea/plan") -> str:
    return encode(payload, session, seq, sender="test.1", topic=topic, secret=SECRET)


def test_round_trip_keeps_every_field_and_the_envelope():
    envelope = decode(_sealed(PLAN, "s1", 7), Plan, topic="/pelea/plan", secret=SECRET)
    assert envelope.body == PLAN
    assert (envelope.session, envelope.sender, envelope.seq, envelope.again) == ("s1", "test.1", 7, False)


def test_optional_nested_payloads_round_trip():
    result = ActionResult("3:0", 3, 0, Step("a", []), "succeeded", "",
                          StateSnapshot([["at", "p1", "gym"]], [FluentValue(["c"], 2.0)]))
    assert decode(_sealed(result), ActionResult).body == result
    bare = ActionResult("3:0", 3, 0, Step("a", []), "failed")
    assert decode(_sealed(bare), ActionResult).body.sensed is None


#: One payload of every topic's type, nested payloads filled in.
EVERY_PAYLOAD = {
    "/pelea/replan_request": ReplanRequest(2, "patient left", StateSnapshot([["at", "p1", "gym"]],
                                                                          [FluentValue(["c"], 2.5)])),
    "/pelea/plan": PLAN,
    "/pelea/status": Status("executing", 3, 1, 0, "", "next: (greet-patient nao p1)"),
    "/pelea/action_dispatch": ActionDispatch("3:1", 3, 1, Step("greet-patient", ["nao", "p1"])),
    "/pelea/action_result": ActionResult("3:1", 3, 1, Step("greet-patient", ["nao", "p1"]), "failed", "no one"),
    "/pelea/state": StateSnapshot([["at", "p1", "gym"], ["can-continue"]], []),
    "/pelea/expected_state": ExpectedState(3, 1, [["greeted", "p1"]]),
    "/robot/command": RobotCommand("3:1", Step("greet-patient", ["nao", "p1"]), [Command("say", ["hello"])]),
    "/robot/sensors": SensorReadings([Reading("person-tracker/detected", ["nao", "p1"])]),
    "/robot/feedback": RobotFeedback("3:1", Step("greet-patient", ["nao", "p1"]), "succeeded", "said",
                                     [Reading("person-tracker/detected", ["nao", "p1"])]),
    "/robot/events": RobotEvent("patient-left", ["p1"]),
}


@pytest.mark.parametrize("topic", sorted(TOPICS))
def test_every_payload_type_is_written_as_asdict_would_and_read_back_equal(topic):
    payload = EVERY_PAYLOAD[topic]
    assert isinstance(payload, TOPICS[topic])
    assert to_plain(payload) == _without_quiet_defaults(asdict(payload))  # the fast writer, against the library's
    assert decode(_sealed(payload, topic=topic), TOPICS[topic], topic=topic, secret=SECRET).body == payload


def _without_quiet_defaults(plain):
    """asdict's output without the fields that stay off the wire at their default (a command's robot "")."""
    if isinstance(plain, list):
        return [_without_quiet_defaults(item) for item in plain]
    if isinstance(plain, dict):
        return {key: _without_quiet_defaults(value) for key, value in plain.items()
                if not (key == "robot" and value == "" and "command" in plain)}
    return plain


def test_a_commands_robot_is_on_the_wire_only_when_it_has_one():
    alone = RobotCommand("3:1", Step("fetch-item", ["tiago", "ball"]), [Command("navigate", ["store1"])])
    named = RobotCommand("3:1", Step("fetch-item", ["tiago", "ball"]), [Command("navigate", ["store1"], "tiago")])
    assert to_plain(alone)["commands"] == [{"command": "navigate", "args": ["store1"]}]
    assert to_plain(named)["commands"] == [{"command": "navigate", "args": ["store1"], "robot": "tiago"}]
    for payload in (alone, named):
        assert decode(_sealed(payload, topic="/robot/command"), RobotCommand, topic="/robot/command",
                      secret=SECRET).body == payload


def test_a_string_where_a_list_belongs_is_refused_not_split_into_letters():
    with pytest.raises(MessageError, match="expected a list, got str 'p1'"):
        to_plain(Step("greet-patient", "p1"))  # type: ignore[arg-type]


def test_world_state_converts_both_ways():
    state = WorldState(frozenset({("at", "p1", "gym"), ("can-continue",)}), {("pose-counter",): 2.0})
    assert state_of(snapshot_of(state)) == state


def _envelope(**changes) -> str:
    data = json.loads(_sealed(PLAN))
    data.update(changes)
    return json.dumps(data)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("not json at all", "not JSON"),
        ('{"v": 1, "type": "Plan"', "not JSON"),
        ("[1, 2, 3]", "not a pelea envelope"),
        (_envelope(v=1), "schema version 1"),
        (_envelope(type="Status"), "type 'Status' where Plan was expected"),
        (_envelope(seq="seven"), "integer 'seq'"),
        (_envelope(body={"plan_id": "x"}), "body.plan_id: expected int, got str"),
        (_envelope(body={**json.loads(_sealed(PLAN))["body"], "steps": "greet"}), "body.steps: expected a list"),
        (_envelope(body={**json.loads(_sealed(PLAN))["body"], "extra": 1}), "unknown field(s) extra"),
        (_envelope(body={"plan_id": 1}), "missing field 'request_id'"),
        (_envelope(body={**json.loads(_sealed(PLAN))["body"], "plan_id": True}), "expected int, got bool"),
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


def _wires(session: str = "s") -> tuple[SessionWire, SessionWire]:
    return SessionWire(session, SECRET, "monitoring"), SessionWire(session, SECRET, "execution")


def test_a_sealed_message_is_taken_once_by_each_reader():
    sender, reader = _wires()
    text = sender.encode("/pelea/plan", PLAN)
    assert reader.decode("/pelea/plan", text).body == PLAN
    with pytest.raises(MessageError, match="replayed"):
        reader.decode("/pelea/plan", text)
    assert SessionWire("s", SECRET, "other").decode("/pelea/plan", text).body == PLAN  # another reader: new to it
    assert reader.decode("/pelea/plan", sender.encode("/pelea/plan", PLAN, again=True)).again


@pytest.mark.parametrize("forge", [
    lambda text: text.replace('"enhsp-opt"', '"kairos"'),  # altered body
    lambda text: text.replace('"seq":1', '"seq":2'),  # altered number
    lambda text: text[: text.index(',"mac"')] + "}",  # no MAC
    lambda text: encode(PLAN, "s", 1, sender="x", topic="/pelea/plan", secret=b"another secret"),  # other key
])
def test_forged_or_altered_messages_are_refused(forge):
    sender, reader = _wires()
    with pytest.raises(MessageError, match="not sealed"):
        reader.decode("/pelea/plan", forge(sender.encode("/pelea/plan", PLAN)))


def test_a_message_moved_to_another_topic_or_session_is_refused():
    sender, reader = _wires()
    status_text = sender.encode("/pelea/status", Status("executing", 1, 0, 0))
    with pytest.raises(MessageError, match="not sealed"):
        reader.decode("/pelea/plan", status_text.replace('"Status"', '"Plan"'))
    with pytest.raises(MessageError, match="is not this run's"):
        SessionWire("t", SECRET, "reader").decode("/pelea/status", status_text)


def test_dispatch_ids_round_trip_and_refuse_garbage():
    assert dispatch_parts(dispatch_id(12, 3)) == (12, 3)
    for bad in ("12", "a:b", ":", "1:-2", ""):
        with pytest.raises(MessageError):
            dispatch_parts(bad)
