"""Every run is also an MCAP recording (rosbag2's storage format), read back here with the mcap reader."""

from __future__ import annotations

import json

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from pelea_py.app.recording import RECORDING_NAME
from tests.system import session_to_its_goal


def test_a_session_s_recording_has_every_dispatch_result_and_event_as_its_trace_does(tmp_path):
    run = session_to_its_goal(tmp_path, ["rehabilitation", "--set", "sim_robot.command_duration=0.05",
                                         "--inject-after", "correct-pose", "patient-left p1"])
    path = run.trace_path().parent / RECORDING_NAME
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None and {s.name for s in summary.schemas.values()} == {"std_msgs/msg/String"}
        recorded = [(channel.topic, json.loads(message.data)) for _, channel, _, message in reader.iter_decoded_messages()]
    by_topic: dict[str, list[dict]] = {}
    for topic, envelope in recorded:
        by_topic.setdefault(topic, []).append(envelope)
    traced = [r for r in run.records() if "message" in r and "rejected" not in r and "other_run" not in r]
    for topic in ("/pelea/action_dispatch", "/pelea/action_result", "/robot/events", "/pelea/plan"):
        assert by_topic.get(topic) == [r["message"] for r in traced if r["topic"] == topic], topic
    events = [e["body"] for e in by_topic["/robot/events"]]
    assert events == [{"name": "patient-left", "args": ["p1"]}]
    assert "search-patient" in [d["body"]["step"]["name"] for d in by_topic["/pelea/action_dispatch"]]
