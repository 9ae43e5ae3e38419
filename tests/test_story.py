"""A session's story from its records: what is the session's, what is refused, what is another run's."""

from __future__ import annotations

from pelea_py.core.payloads import ActionDispatch, Status, Step
from pelea_py.core.trace import trace_record
from pelea_py.report.story import tell, timeline_svg
from pelea_py.ros.envelope import SessionWire

OURS, THEIRS = b"o" * 32, b"t" * 32


def _records(wire: SessionWire, reader: SessionWire, count: int, start: float) -> list[dict]:
    records = []
    for index in range(count):
        dispatch = ActionDispatch(f"1:{index}", 1, index, Step("wave", ["nao"]))
        record = trace_record("/pelea/action_dispatch", wire.encode("/pelea/action_dispatch", dispatch), reader.check)
        records.append({**record, "t": start + index})
    return records


def test_another_runs_messages_are_counted_apart_and_a_forgery_is_rejected():
    """Two runs on one ROS domain hear each other: the other's messages, sealed with its own secret,
    are ignored here but were shown in red as 'rejected (318)', as if the session were attacked."""
    ours = SessionWire("run-a", OURS, "monitoring")
    reader = SessionWire("run-a", OURS, "pelea_observer")
    status = trace_record("/pelea/status", ours.encode("/pelea/status", Status("executing", 1, 0, 0)), reader.check)
    records = [{**status, "t": 0.0}, *_records(ours, reader, 2, 1.0)]
    records += _records(SessionWire("run-b", THEIRS, "monitoring"), reader, 3, 1.5)  # the other run
    records += _records(SessionWire("run-a", THEIRS, "intruder"), reader, 1, 2.5)  # claims this session: forged
    story = tell(records)
    assert [span.action for span in story.spans] == ["wave", "wave"]
    assert story.other_runs == 3
    assert len(story.rejected) == 1
    picture = timeline_svg(story)
    assert "other runs ignored (3)" in picture and "rejected (1)" in picture


def test_a_run_stopped_before_its_first_status_tells_its_own_messages_as_its_own():
    """The session is read from the trace's opening record: with no status yet, the run's own
    dispatches were counted as another run's."""
    ours = SessionWire("run-a", OURS, "execution")
    reader = SessionWire("run-a", OURS, "pelea_observer")
    records = [{"t": 0.0, "topic": "launcher", "started": True, "session": "run-a"}, *_records(ours, reader, 2, 1.0)]
    story = tell(records)
    assert (len(story.spans), story.other_runs, story.start) == (2, 0, 0.0)


def test_a_node_that_died_and_was_restarted_is_in_the_timeline_and_the_report(tmp_path):
    """The console said NODE monitoring killed by signal 9: restarted (1); the report said nothing."""
    from pelea_py.report.page import report_html

    ours = SessionWire("run-a", OURS, "execution")
    reader = SessionWire("run-a", OURS, "pelea_observer")
    restart = {"t": 1.5, "topic": "launcher", "restart": {"node": "monitoring", "code": -9, "count": 1, "pid": 4242}}
    records = [{"t": 0.0, "topic": "launcher", "started": True, "session": "run-a"}, *_records(ours, reader, 2, 1.0),
               restart]
    story = tell(records)
    assert story.restarts == [(1.5, "node monitoring killed by signal 9: restarted (1)")]
    assert "node monitoring killed by signal 9" in timeline_svg(story)
    assert "1.50 s: node monitoring killed by signal 9: restarted (1)" in report_html(tmp_path, story)


def test_a_forgery_naming_another_session_is_rejected_not_counted_as_another_run():
    """Forgeries that named another session landed under 'other runs ignored': only a message whole as
    another run's (sealed, of its topic's type, from a sender named as senders are) is counted apart."""
    import json

    reader = SessionWire("run-a", OURS, "pelea_observer")
    theirs = SessionWire("run-b", THEIRS, "monitoring")
    whole = theirs.encode("/pelea/status", Status("executing", 1, 0, 0))
    body = json.loads(whole)
    forged = [
        whole.replace('"type":"Status"', '"type":"Plan"'),  # not its topic's type
        json.dumps({**body, "sender": "x"}),  # not a sender's name
        json.dumps({**body, "body": {"phase": 3}}),  # not a status
        json.dumps({k: v for k, v in body.items() if k != "mac"}),  # not sealed at all
    ]
    records = [{**trace_record("/pelea/status", whole, reader.check), "t": 1.0}]
    records += [{**trace_record("/pelea/status", text, reader.check), "t": 2.0 + i} for i, text in enumerate(forged)]
    assert records[0]["other_run"] == "run-b"
    story = tell([{"t": 0.0, "topic": "launcher", "started": True, "session": "run-a"}, *records])
    assert (story.other_runs, len(story.rejected)) == (1, 4)


def test_a_refused_message_is_traced_by_its_size_and_digest_never_its_text():
    """700 unsigned messages of 480 KB were kept whole in the trace, up to its cap."""
    reader = SessionWire("run-a", OURS, "pelea_observer")
    padded = '{"v":2,"type":"Status","session":"run-a","pad":"' + "y" * 480_000 + '"}'
    record = trace_record("/pelea/status", padded, reader.check)
    assert set(record) == {"t", "topic", "rejected", "size", "digest"}
    assert record["size"] == len(padded) and len(record["digest"]) == 16
    other = trace_record("/pelea/status", SessionWire("run-b", THEIRS, "monitoring").encode(
        "/pelea/status", Status("executing", 1, 0, 0)), reader.check)
    assert set(other) == {"t", "topic", "other_run", "size", "digest"}


def test_a_trace_filled_by_a_flood_is_read_to_its_end(tmp_path):
    """A trace filled by refused messages hid a finished session: the report read the first 64 MB and
    said '1 steps, 0 event(s), no outcome' for a session that had reached its goal."""
    import json

    from pelea_py.report.story import KEPT_REFUSED, read_trace

    ours = SessionWire("run-a", OURS, "monitoring")
    reader = SessionWire("run-a", OURS, "pelea_observer")
    flood = json.dumps({"t": 1.0, "topic": "/pelea/state", "rejected": "not sealed with the run's secret (no MAC)",
                        "size": 491520, "digest": "0123456789abcdef", "pad": "z" * 300})
    finished = trace_record("/pelea/status", ours.encode("/pelea/status", Status("finished", 1, 3, 0, "goal-reached",
                                                                                   "all goals hold")), reader.check)
    trace = tmp_path / "trace.jsonl"
    with trace.open("w") as out:
        out.write(json.dumps({"t": 0.0, "topic": "launcher", "started": True, "session": "run-a"}) + "\n")
        out.write((flood + "\n") * 220_000)  # about 80 MB of refusals
        out.write(json.dumps({**finished, "t": 9.0}) + "\n")
    assert trace.stat().st_size > 64 * 1024 * 1024
    records = read_trace(trace)
    assert len(records) == 1 + KEPT_REFUSED + 1 + 1  # the start, the first refusals, the outcome, the count
    story = tell(records)
    assert story.outcome is not None and story.outcome[1] == "goal-reached"
    assert story.rejected_count == 220_000 and "rejected (220000)" in timeline_svg(story)
