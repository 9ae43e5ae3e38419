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
    from pelea_py.report.story import report_html

    ours = SessionWire("run-a", OURS, "execution")
    reader = SessionWire("run-a", OURS, "pelea_observer")
    restart = {"t": 1.5, "topic": "launcher", "restart": {"node": "monitoring", "code": -9, "count": 1, "pid": 4242}}
    records = [{"t": 0.0, "topic": "launcher", "started": True, "session": "run-a"}, *_records(ours, reader, 2, 1.0),
               restart]
    story = tell(records)
    assert story.restarts == [(1.5, "node monitoring killed by signal 9: restarted (1)")]
    assert "node monitoring killed by signal 9" in timeline_svg(story)
    assert "1.50 s: node monitoring killed by signal 9: restarted (1)" in report_html(tmp_path, story)
