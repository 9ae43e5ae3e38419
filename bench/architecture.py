"""Across the real node processes: event-to-corrective-command reaction, and per-action overhead.

Both run the rehabilitation session with twelve poses and instantaneous robot
commands, so what is measured is the architecture (DDS hops, monitoring,
decision support), not the robot. The bench process is itself a ROS node on
the run's private, localhost-only domain: it publishes ``patient-left p1`` on
``/robot/events`` and stops the clock when ``/robot/command`` carries the
corrective action.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from pelea_py.app.launcher import Launcher, model_config
from pelea_py.core import topics
from pelea_py.core.codec import MessageError
from pelea_py.core.payloads import RobotEvent
from pelea_py.ros.envelope import SessionWire
from pelea_py.ros.node import ros_environment
from pelea_py.ros.qos import qos_for, reader_qos
from pelea_py.ros.seal import read_secret

ROOT = Path(__file__).resolve().parents[1]
POSES = 12


def _model(folder: Path) -> Path:
    text = (ROOT / "scenarios" / "rehabilitation" / "model.xml").read_text()
    path = folder / "rehabilitation-12.xml"
    path.write_text(text.replace('args="e1" value="3"', f'args="e1" value="{POSES}"'))
    return path


class _Probe:
    """A bench node: timestamps what it sees, injects events when told."""

    def __init__(self, rclpy, node, String) -> None:
        self.rclpy, self.node, self.String = rclpy, node, String
        self.reset(None)
        self.events = node.create_publisher(String, topics.ROBOT_EVENTS, qos_for(topics.ROBOT_EVENTS))
        for topic, handler in ((topics.ACTION_DISPATCH, self._dispatch), (topics.ROBOT_COMMAND, self._command),
                               (topics.PLAN, self._plan), (topics.STATUS, self._status)):
            node.create_subscription(String, topic, self._decoder(topic, handler), reader_qos(topic))

    def reset(self, wire: SessionWire | None) -> None:
        """Ready for a new session (``wire``: the session's, to read it)."""
        self.dispatches: list[tuple[float, str]] = []
        self.commands: list[tuple[float, str]] = []
        self.plans: list[str] = []
        self.finished: float | None = None
        self.on_dispatch = None
        self.wire = wire

    def _decoder(self, topic, handler):
        def receive(message) -> None:
            try:
                envelope = self.wire.decode(topic, message.data) if self.wire else None
            except MessageError:  # a previous session's latched message: not this one's
                return
            if envelope is not None and not envelope.again:
                handler(envelope.body)

        return receive

    def _dispatch(self, body) -> None:
        self.dispatches.append((time.perf_counter(), body.step.name))
        if self.on_dispatch:
            self.on_dispatch(body.step.name)

    def _command(self, body) -> None:
        self.commands.append((time.perf_counter(), body.step.name))

    def _plan(self, body) -> None:
        self.plans.append(body.engine)

    def _status(self, body) -> None:
        if body.phase == "finished" and self.finished is None:
            self.finished = time.perf_counter()

    def inject(self) -> float:
        started = time.perf_counter()
        self.events.publish(self.String(data=self.wire.encode(topics.ROBOT_EVENTS, RobotEvent("patient-left", ["p1"]))))
        return started

    def spin_until(self, condition, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.rclpy.spin_once(self.node, timeout_sec=0.01)
            if condition():
                return True
        return False


def _session(folder: Path, name: str, settings: dict, domain_id: int):
    config = model_config(str(_model(folder)), folder / name, catalogue_dir=ROOT / "catalogues" / "rehabilitation")
    config.settings = settings
    launcher = Launcher(config, domain_id)
    launcher.start()
    return launcher, SessionWire(config.session, read_secret(config.secret_file), "pelea_bench")


def run(repetitions: int = 30, domain_id: int = 77, echo=print) -> dict:
    import os

    os.environ.update(ros_environment(domain_id))
    import rclpy
    from std_msgs.msg import String

    rclpy.init()
    node = rclpy.create_node("pelea_bench")
    probe = _Probe(rclpy, node, String)
    results: dict = {}
    with tempfile.TemporaryDirectory(prefix="pelea-bench-") as tmp:
        folder = Path(tmp)
        try:
            results["overhead"] = _overhead(folder, probe, domain_id, echo)
            results["reaction"] = _reaction(folder, probe, domain_id, repetitions, echo)
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
    return results


def _overhead(folder: Path, probe: _Probe, domain_id: int, echo) -> dict:
    launcher, wire = _session(folder, "nominal", {"sim_robot": {"command_duration": 0.0}}, domain_id)
    probe.reset(wire)
    try:
        probe.spin_until(lambda: probe.finished is not None, 180)
    finally:
        launcher.stop()
    times = [t for t, _ in probe.dispatches]
    gaps = [b - a for a, b in zip(times, times[1:])]
    result = {"actions": len(times), "median_ms_per_action": round(statistics.median(gaps) * 1000, 3),
              "p90_ms_per_action": round(sorted(gaps)[int(0.9 * len(gaps))] * 1000, 3)}
    echo(f"architecture overhead: {result['median_ms_per_action']} ms per action (p90 {result['p90_ms_per_action']}) "
         f"over {result['actions']} actions")
    return result


def _reaction(folder: Path, probe: _Probe, domain_id: int, repetitions: int, echo) -> dict:
    settings = {"sim_robot": {"command_duration": 0.0}}
    launcher, wire = _session(folder, "reaction", settings, domain_id)
    probe.reset(wire)
    samples: list[float] = []
    injected: list[float] = []

    poses_since_reaction = [0]

    def on_dispatch(name: str) -> None:
        # At the fourth pose of each recovery: one event at a time, as between two real walk-aways.
        if name != "execute-pose" or len(injected) != len(samples) or len(samples) >= repetitions:
            return
        poses_since_reaction[0] += 1
        if poses_since_reaction[0] >= 4:
            poses_since_reaction[0] = 0
            injected.append(probe.inject())

    def reacted() -> bool:
        if len(injected) > len(samples):
            hit = [t for t, name in probe.commands if name == "search-patient" and t > injected[-1]]
            if hit:
                samples.append(hit[0] - injected[-1])
        return len(samples) >= repetitions

    probe.on_dispatch = on_dispatch
    try:
        probe.spin_until(lambda: reacted() or probe.finished is not None, 300)
    finally:
        launcher.stop()
    ordered = sorted(samples)
    served = [engine for engine in probe.plans[1:]]
    result = {"n": len(samples),
              "median_ms": round(statistics.median(ordered) * 1000, 3) if samples else None,
              "p90_ms": round(ordered[int(0.9 * len(ordered))] * 1000, 3) if samples else None,
              "plans_served_by": {e: served.count(e) for e in sorted(set(served))}}
    echo(f"event -> corrective command: median {result['median_ms']} ms, p90 {result['p90_ms']} ms "
         f"over {result['n']} events; recovery plans by {result['plans_served_by']}")
    return result
