"""The launcher's own node: a JSONL trace of every message and a readable timeline.

It listens to every topic as raw text (a malformed message is traced as such,
never raised), prints what a person wants to follow — plans with engine and
planning time, dispatches, results, events, replans and why, the outcome — and
can inject an exogenous event when a given action starts, for demos and tests.

It checks every message as the nodes do (:class:`pelea_py.ros.envelope.SessionWire`):
what they would refuse — a stranger's, forged or replayed message — is traced
with ``rejected`` and its reason and shown briefly on the timeline, never as
part of the session.
"""

from __future__ import annotations

import contextlib
import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from rclpy.node import Node
from std_msgs.msg import String

from pelea_py.app.injection import Injector
from pelea_py.app.recording import RECORDING_NAME, Recording
from pelea_py.app.sides import Split
from pelea_py.core import topics
from pelea_py.core.flood import FloodGauge
from pelea_py.core.payloads import RobotEvent
from pelea_py.core.stall import Stall, StallWatch
from pelea_py.core.topics import TOPICS, ros_name
from pelea_py.core.trace import exit_cause, is_real, trace_record
from pelea_py.ros.envelope import SessionWire
from pelea_py.ros.heartbeats import LinkFollower, send_heartbeats
from pelea_py.ros.node import Rejections
from pelea_py.ros.qos import qos_for, reader_qos

#: The trace of one run stops growing here (a flood of garbage for hours would fill the disk); a refused
#: message is one short line in it (its size and digest), so this holds a flood of hundreds of thousands.
TRACE_CAP = 64 * 1024 * 1024
#: A whole run folder (trace, logs, ROS's logs, memory, compiled files) stops the trace here: the runs
#: folder keeps 50 runs, and each must stay small whatever a stranger sends.
RUN_FOLDER_CAP = 128 * 1024 * 1024
#: Seconds between two measures of the run folder (its logs grow beside the trace).
MEASURE_EVERY = 5.0


def folder_bytes(folder: Path, skip: Path | None = None) -> int:
    """The bytes of every file under ``folder`` (but ``skip``); files that vanish meanwhile count nothing."""
    total = 0
    for root, _, files in os.walk(folder):
        for name in files:
            path = Path(root) / name
            if path != skip:
                with contextlib.suppress(OSError):
                    total += path.lstat().st_size
    return total


class Observer(Node):
    def __init__(self, trace_path: Path, session: str, secret: bytes, echo: Callable[[str], None] = print,
                 injector: Injector | None = None, namespace: str = "", split: Split | None = None,
                 robot_topics: tuple[tuple[str, str], ...] = ()) -> None:
        name = "pelea_observer_robot" if split and split.side == "robot" else "pelea_observer"
        super().__init__(name, namespace=namespace or None)
        self.session = session
        self.wire = SessionWire(session, secret, name)
        self.trace_path = trace_path
        self.trace: IO[str] = open(trace_path, "a", encoding="utf-8")
        self.recording = Recording(trace_path.parent / RECORDING_NAME)  # the same session for ROS's tools
        self.trace_bytes, self.trace_full = 0, False
        self.disk_trouble = ""  # why the trace could not be written (a full disk): the session stops
        self.budget = TRACE_CAP
        self.measured = -MEASURE_EVERY
        self.unflushed = False
        self.last_heard = time.monotonic()  # when the session's last message came: the end of a run waits for quiet
        self.flood = FloodGauge()  # strangers' messages by the second: a flood fills the trace's readers (see session)
        self.create_timer(0.1, self.flush)  # written in batches: a flood must not cost a system call per message
        self.echo = echo
        self.started = time.monotonic()
        # The console counts from here: the report and the timelines count from the same moment.
        self._write({"t": round(time.time(), 6), "topic": "launcher", "started": True, "session": session,
                     "namespace": namespace})
        self.outcome: dict | None = None
        self.outcome_line = ""
        self.refused: str = ""  # why the session must stop before its first action
        self.injector = injector or Injector([])
        self.first_plan_seen = False
        self.no_plan_said = ""  # why the last request got no plan, as the console said it
        self.last_dispatch = ""  # the dispatch shown last: a result of another one is said to be
        self.event_publisher = self.create_publisher(String, ros_name(topics.ROBOT_EVENTS), qos_for(topics.ROBOT_EVENTS))
        self.last_phase_message = ""
        self.replans_shown = 0
        self.shown: set[tuple] = set()
        self.other_runs: set[str] = set()  # sessions of other runs heard on this domain
        self.rejections = Rejections(self.say)  # "rejected a message on TOPIC: why", never shown as the session's
        self.subscriptions_by_topic = {
            topic: self.create_subscription(String, ros_name(topic), self._receiver(topic), reader_qos(topic)) for topic in TOPICS
        }

        self.side = split.side if split else ""
        self.link: LinkFollower | None = None
        if split is not None:  # a split run: say this side is alive, and follow the other side's heartbeats
            send_heartbeats(self, self.wire, split.side)
            self.link = LinkFollower(self, self.wire, split.other_side, self.say)
        for topic, type_name in robot_topics:  # a ROS 2 robot's typed sensor topics, into the recording
            self._record_robot_topic(topic, type_name)
        self.stalls = StallWatch()  # a node that has stopped hearing (see pelea_py.core.stall)
        self.stalled: tuple[Stall, float] | None = None
        self.create_timer(0.5, self._check_stalls)

    @property
    def link_gone(self) -> str:
        """Why a split run's other side is given up (a link lost for too long), or ""."""
        return self.link.gone if self.link is not None else ""

    def session_time(self) -> float:
        """Monotonic, but stopped while a split run's link is lost (nothing can be answered then)."""
        return self.link.session_time() if self.link is not None else time.monotonic()

    def _check_stalls(self) -> None:
        if self.outcome is None and self.stalled is None:
            self.stalled = self.stalls.check(self.session_time())

    def matched_everything(self) -> bool:
        """Whether every topic a node publishes on is matched, so the trace will miss nothing."""
        return all(s.get_publisher_count() >= 1 for t, s in self.subscriptions_by_topic.items() if t != topics.ROBOT_EVENTS)

    def _receiver(self, topic: str):
        def receive(message: String) -> None:
            now = time.monotonic()
            record = trace_record(topic, message.data, self.wire.check)
            self._write(record)
            if "rejected" in record or "other_run" in record:
                # a stranger's: it keeps no run's end waiting, unless it comes as a flood (see session.drained)
                self.flood.heard(now)
                if "rejected" in record:
                    self.rejections.count(topic, record["rejected"])
                else:
                    self.note_other_run(record["other_run"])
                return
            self.last_heard = now
            if is_real(record, self.session):
                self._record(topic, message.data, record)
                try:
                    self.stalls.heard(topic, record["message"]["body"], self.session_time(), record["message"]["sender"])
                    self.show(topic, record["message"]["body"])
                except (KeyError, TypeError, ValueError, AttributeError):
                    pass  # not ours to judge: the nodes reject it and the trace keeps it

        return receive

    def _record(self, topic: str, text: str, record: dict) -> None:
        """A message of the session into the MCAP recording too (not once the trace is full or failing)."""
        if self.disk_trouble or self.trace_full or self.recording.closed:
            return
        sent = record["message"].get("sent")
        try:
            self.recording.write(topic, text, time.time_ns(),
                                 int(sent * 1e9) if isinstance(sent, (int, float)) else None)
        except OSError as error:
            self._cannot_write(error)

    def _record_robot_topic(self, topic: str, type_name: str) -> None:
        from pelea_py.ros.interface_types import InterfaceError, import_type, plain
        from pelea_py.ros.message_definitions import definition

        try:
            self.recording.add_type(type_name, definition(type_name))
            kind = import_type(type_name)
        except InterfaceError as error:
            self.say(f"not recording {topic}: {error}")
            return

        def receive(message: Any) -> None:
            if self.disk_trouble or self.trace_full or self.recording.closed:
                return
            try:
                self.recording.write_typed(topic, type_name, plain(message), time.time_ns())
            except OSError as error:
                self._cannot_write(error)

        self.create_subscription(kind, topic, receive, 10)

    def note_other_run(self, session: str) -> None:
        """Another run on the same ROS domain: said once per run, counted apart, never shown as rejected."""
        if session not in self.other_runs:
            self.other_runs.add(session)
            self.say(f"another run is on this ROS domain (session {session}): its messages are ignored")

    def note_stall(self, stall: Stall, waited: float, action: str) -> None:
        """A node that has stopped hearing: in the trace and on the timeline, with what is done about it."""
        record = {"node": stall.node, "topic": stall.topic, "what": stall.what, "waited": round(waited, 3), "action": action}
        self._write({"t": round(time.time(), 6), "topic": "launcher", "stall": record})
        self.say(f"STALL: {stall.line(waited)}: {action}")

    def note_restart(self, node: str, code: int, count: int, pid: int) -> None:
        """The launcher restarted a dead node: in the trace and on the timeline."""
        self.stalls.restarted(node, self.session_time())
        cause = exit_cause(code)
        restart = {"node": node, "code": code, "count": count, "pid": pid}
        self._write({"t": round(time.time(), 6), "topic": "launcher", "restart": restart})
        self.say(f"NODE {node} {cause}: restarted ({count})")

    def _write(self, record: dict) -> None:
        if self.disk_trouble:
            return
        line = json.dumps(record) + "\n"
        if self.trace_bytes + len(line) > self._budget():  # a flood must not fill the disk: say so once, then count
            if not self.trace_full:
                self.trace_full = True
                self._append(json.dumps({"t": record["t"], "topic": "observer", "trace_full": self.trace_bytes}) + "\n")
                self.flush()
                self.say(f"the run folder reached its cap ({RUN_FOLDER_CAP // (1024 * 1024)} MB in all, the trace at "
                         f"most {TRACE_CAP // (1024 * 1024)} MB): later messages are not traced")
            return
        self.trace_bytes += len(line)
        self._append(line)

    def _budget(self) -> int:
        """What the trace may still hold: its own cap, and what the run folder's cap leaves beside the
        logs (measured every few seconds, not at every message)."""
        now = time.monotonic()
        if now - self.measured >= MEASURE_EVERY:
            self.measured = now
            others = folder_bytes(self.trace_path.parent, skip=self.trace_path)
            self.budget = max(0, min(TRACE_CAP, RUN_FOLDER_CAP - others))
        return self.budget

    def _append(self, line: str) -> None:
        try:
            self.trace.write(line)
        except OSError as error:
            self._cannot_write(error)
        self.unflushed = True

    def flush(self) -> None:
        if self.unflushed and not self.disk_trouble:
            self.unflushed = False
            try:
                self.trace.flush()
            except OSError as error:
                self._cannot_write(error)

    def _cannot_write(self, error: OSError) -> None:
        """A full disk (or one gone): the trace stops, and the session is stopped (see session)."""
        self.disk_trouble = f"cannot write the trace {self.trace_path} ({error.strerror or error})"

    def say(self, text: str) -> None:
        self.echo(f"[{time.monotonic() - self.started:7.2f}s] {text}")

    def say_outcome(self) -> None:
        """The session's outcome, as it came: the last line of its story."""
        if self.outcome_line:
            self.say(self.outcome_line)
            self.outcome_line = ""

    def show(self, topic: str, body: dict) -> None:
        """One of this run's messages on the timeline (and the outcome, from its status)."""
        if self.seen_before(topic, body):
            return  # sent again after a restart: in the trace, not twice on the timeline
        handler = {
            topics.PLAN: self.show_plan,
            topics.ACTION_DISPATCH: self.show_dispatch,
            topics.ACTION_RESULT: self.show_result,
            topics.STATUS: self.show_status,
            topics.ROBOT_EVENTS: self.show_event,
        }.get(topic)
        if handler:
            handler(body)

    def seen_before(self, topic: str, body: dict) -> bool:
        identity = {
            topics.PLAN: lambda: body["plan_id"],
            topics.ACTION_DISPATCH: lambda: body["dispatch_id"],
            topics.ACTION_RESULT: lambda: (body["dispatch_id"], body["status"]),
        }.get(topic)
        if identity is None:
            return False
        key = (topic, identity())
        if key in self.shown:
            return True
        self.shown.add(key)
        return False

    @staticmethod
    def step_text(step: dict) -> str:
        return f"({' '.join([step['name'], *step['args']])})"

    def show_plan(self, plan: dict) -> None:
        if plan["status"] != "solved":
            self.say(f"NO PLAN from {plan['engine']} ({plan['message']})")
            self.no_plan_said = plan["message"]
            return
        self.no_plan_said = ""  # a plan came after it: a later verdict is not that one
        if not self.first_plan_seen:
            self.first_plan_seen = True
            steps = [(s["name"], s["args"]) for s in plan["steps"]]
            unmatched = self.injector.unmatched_by(steps)
            if unmatched:
                self.refused = (f"--inject-after {unmatched[0].after.text()}: no step of the first plan matches it "
                                f"(plan: {', '.join(' '.join([n, *a]) for n, a in steps)}); stopped at the first plan")
        self.say(f"PLAN {plan['plan_id']}: {len(plan['steps'])} steps by {plan['engine']} in {plan['planning_seconds']:.3f} s")
        for number, step in enumerate(plan["steps"], 1):
            self.echo(f"{'':12}{number:3}. {self.step_text(step)}")

    def show_dispatch(self, dispatch: dict) -> None:
        self.last_dispatch = dispatch["dispatch_id"]
        self.say(f"-> {self.step_text(dispatch['step'])}")
        for event in self.injector.dispatched(dispatch["step"]["name"], dispatch["step"]["args"]):
            self.publish_event(event)

    def publish_event(self, event: RobotEvent) -> None:
        self.event_publisher.publish(String(data=self.wire.encode(topics.ROBOT_EVENTS, event)))

    def show_result(self, result: dict) -> None:
        mark = "ok" if result["status"] == "succeeded" else result["status"].upper()
        detail = f" ({result['message']})" if result["status"] != "succeeded" and result.get("message") else ""
        if self.last_dispatch and result.get("dispatch_id") != self.last_dispatch:  # not of the step shown last
            detail += f" [the earlier dispatch {result.get('dispatch_id')}]"
        self.say(f"   {mark:9} {self.step_text(result['step'])}{detail}")

    def show_event(self, event: dict) -> None:
        self.say(f"EVENT {event['name']} {' '.join(event['args'])}")

    def show_status(self, status: dict) -> None:
        replanned = status["replans"] > self.replans_shown
        if status["phase"] == "planning" and (replanned or status["message"] != self.last_phase_message):
            self.say(f"REPLAN: {status['message']}" if status["replans"] else f"planning: {status['message']}")
        elif status["phase"] == "executing" and replanned:  # the new plan was ready at once
            self.say(f"REPLAN: {status['message'].rsplit('; next: ', 1)[0]}")
        self.replans_shown = max(self.replans_shown, status["replans"])
        self.last_phase_message = status["message"] if status["phase"] == "planning" else ""
        if status["phase"] == "finished" and self.outcome is None:
            self.outcome = status
            label = "GOAL REACHED" if status["outcome"] == "goal-reached" else f"FINISHED: {status['outcome']}"
            why = "" if status["message"] == self.no_plan_said else f"{status['message']}; "  # said just above
            # Said once the messages still on their way are in (see say_outcome): the last result can
            # come after monitoring's verdict on it, and GOAL REACHED read before the last "ok".
            self.outcome_line = f"{label} ({why}{status['replans']} replan(s))"

    def close(self) -> None:
        try:
            self.trace.close()  # flushes what is left
        except OSError as error:
            self._cannot_write(error)
        try:
            self.recording.close()  # its index: ros2 bag info reads the summary
        except OSError as error:  # a full disk: the messages written so far stay readable
            self._cannot_write(error)
