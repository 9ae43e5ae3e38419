"""The editor inside a running session: its own rclpy node on the session's domain, no rosbridge.

A run is found by its ``current-run.json`` (the file ``pelea inject`` and
``pelea status`` read): domain id, session, run folder, the launcher's pid.
The editor's node listens to every topic of that run as raw text, like the
run's own observer, and hands each record to the page over a websocket; it
publishes an exogenous event exactly as ``pelea inject`` does, after the same
check of the event's arguments. Records are kept from the run's trace first
(what happened before the editor attached), then from the node; a record seen
both ways is given once.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pelea_py.app.runs import current_run
from pelea_py.core import topics
from pelea_py.core.trace import trace_record
from pelea_py.errors import PeleaError
from pelea_py.report.story import read_trace

Listener = Callable[[dict[str, Any]], None]
#: Seconds after which the trace is read again even if a topic has no publisher yet.
CATCH_UP_WITHIN = 10.0
#: Seconds the run's observer may keep trace lines before writing them (it flushes every 0.1 s).
TRACE_BATCH = 0.5


class LiveError(PeleaError):
    """Something the Run panel cannot do now; the message is for the page."""


def _key(record: dict[str, Any]) -> str:
    """A message is the same seen twice (trace and node); garbage is told apart by its time."""
    message = record.get("message")
    return json.dumps([record.get("topic"), message if message is not None else record.get("t")], sort_keys=True)


class SessionLink:
    """The editor's node in one session: every record of its topics, and the event publisher."""

    def __init__(self, run: dict[str, Any]) -> None:
        from pelea_py.ros.envelope import SessionWire
        from pelea_py.ros.node import ros_environment
        from pelea_py.ros.seal import SECRET_NAME, SecretError, read_secret

        self.run = run
        self.session = str(run["session"])
        try:  # the editor speaks in the run as one of its processes, or not at all
            self.wire = SessionWire(self.session, read_secret(Path(run["run_dir"]) / SECRET_NAME), "pelea_editor")
        except SecretError as error:
            raise LiveError(str(error)) from None
        self.records: list[dict[str, Any]] = []
        self._seen: set[str] = set()
        self._lock = threading.Lock()
        self.listeners: list[Listener] = []
        self.trace = Path(run["run_dir"]) / "trace.jsonl"
        self._read_trace()
        os.environ.update(ros_environment(int(run["domain_id"]), log_dir=Path(run["run_dir"]) / "ros-log",
                                          peer=run.get("peer") or ""))
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import String

        from pelea_py.core.topics import ros_name
        from pelea_py.ros.qos import qos_for, reader_qos

        self._string = String
        from rclpy.signals import SignalHandlerOptions

        self.context = Context()  # the server's Ctrl-C stays the server's: rclpy installs no handler
        rclpy.init(context=self.context, domain_id=int(run["domain_id"]), signal_handler_options=SignalHandlerOptions.NO)
        # In the session's namespace, if it has one: its topics are relative, as the nodes' are.
        self.node = rclpy.create_node("pelea_editor", context=self.context, start_parameter_services=False,
                                      enable_rosout=False, namespace=run.get("namespace") or None)
        self._subscriptions = [self.node.create_subscription(String, ros_name(topic), self._receiver(topic), reader_qos(topic))
                               for topic in topics.TOPICS]
        self.events = self.node.create_publisher(String, ros_name(topics.ROBOT_EVENTS), qos_for(topics.ROBOT_EVENTS))
        # What is published between the trace's reading and the node's discovery reaches neither: the
        # trace is read once more when the node hears the session (a record seen twice is given once).
        self._matched: float | None = None  # when every topic of the session had a publisher
        self._started = time.monotonic()
        self._catch_up_timer = self.node.create_timer(0.25, self._catch_up)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._running = True
        self.thread = threading.Thread(target=self._spin, name="pelea-editor-ros", daemon=True)
        self.thread.start()

    def _read_trace(self) -> None:
        for record in read_trace(self.trace) if self.trace.is_file() else []:
            self._add(record)

    def _catch_up(self) -> None:
        """Once the node hears every topic of the session (or after 10 s), the trace is read again —
        half a second later, as the run's observer writes its trace in batches."""
        now = time.monotonic()
        if self._matched is None and (all(s.get_publisher_count() > 0 for s in self._subscriptions)
                                      or now - self._started >= CATCH_UP_WITHIN):
            self._matched = now
        if self._matched is None or now - self._matched < TRACE_BATCH:
            return
        self.node.destroy_timer(self._catch_up_timer)
        self._read_trace()

    def _spin(self) -> None:
        while self._running and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # a shutdown racing the spin: the link is closing
                if self._running:
                    time.sleep(0.05)

    def _receiver(self, topic: str):
        def receive(message) -> None:
            self._add(trace_record(topic, message.data, self.wire.check))  # as the run's trace keeps it

        return receive

    def _add(self, record: dict[str, Any]) -> None:
        key = _key(record)
        with self._lock:
            if key in self._seen:
                return
            self._seen.add(key)
            self.records.append(record)
            listeners = list(self.listeners)
        for listener in listeners:
            listener(record)

    def subscribe(self, listener: Listener) -> list[dict[str, Any]]:
        """Start telling ``listener`` every new record; returns those before it."""
        with self._lock:
            self.listeners.append(listener)
            return list(self.records)

    def unsubscribe(self, listener: Listener) -> None:
        with self._lock:
            if listener in self.listeners:
                self.listeners.remove(listener)

    def inject(self, event: str, args: list[str]) -> str:
        """Publish an exogenous event as ``pelea inject`` does, after its checks."""
        from pelea_py.core.payloads import RobotEvent
        from pelea_py.core.usecase import UnknownEventError, UseCaseInfo

        info = UseCaseInfo.load(self.run["usecase"]) if self.run.get("usecase") else UseCaseInfo.plain("pddl")
        try:
            info.event(event).check_objects(args, self.run.get("objects", {}))
        except UnknownEventError as error:
            raise LiveError(f"{error}; nothing published") from None
        if not _is_pelea_run(int(self.run.get("pid", 0))):  # another run's robot may listen on the domain
            raise LiveError(f"the session {self.run.get('session', '')} has ended; nothing published (start a new one)")
        if self.events.get_subscription_count() < 1:
            raise LiveError("the simulated robot is not listening on /robot/events; nothing published")
        self.events.publish(self._string(data=self.wire.encode(topics.ROBOT_EVENTS, RobotEvent(event, list(args)))))
        return f"published {' '.join([event, *args])} to /robot/events"

    def close(self) -> None:
        self._running = False
        self.thread.join(timeout=5)
        try:
            self.executor.shutdown(timeout_sec=1)
            self.node.destroy_node()
        finally:
            self.context.try_shutdown()


class RunControl:
    """The Run panel's session: started by the editor (as ``pelea run`` does) or attached to."""

    def __init__(self, runs_root: Path) -> None:
        self.runs_root = runs_root
        self.process: subprocess.Popen | None = None
        self.log: Path | None = None
        self.link: SessionLink | None = None

    def start(self, model: Path, problem: str | None, target: str, settings: list[str], timeout: float) -> dict:
        """``pelea run MODEL`` in its own process group; attached once its run is announced."""
        if self.process is not None and self.process.poll() is None:
            raise LiveError("a session started here is still running: stop it first")
        if current_run(self.runs_root) is not None:
            raise LiveError(f"a session is already running in {self.runs_root}: attach to it or stop it")
        self.detach()
        self.runs_root.mkdir(parents=True, exist_ok=True)
        command = [sys.executable, "-m", "pelea_py.cli", "run", str(model), "--target", target,
                   "--runs-dir", str(self.runs_root), "--timeout", str(timeout)]
        command += ["--problem", problem] if problem else []
        for setting in settings:
            command += ["--set", setting]
        self.log = self.runs_root / "editor-run.log"
        with self.log.open("w") as log:
            self.process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise LiveError(f"the session did not start: {self._log_tail()}")
            run = current_run(self.runs_root)
            if run is not None and run.get("pid") == self.process.pid:
                return self.attach(run)
            time.sleep(0.1)
        raise LiveError("the session was not announced within 60 s")

    def ended(self) -> dict | None:
        """How the session started here ended: its exit code and what it says (None: none ended)."""
        if self.process is None or self.process.poll() is None:
            return None
        from pelea_py.app.session import exit_meaning

        code = self.process.returncode
        return {"pid": self.process.pid, "code": code, "meaning": exit_meaning(code)}

    def attach(self, run: dict | None = None, namespace: str = "") -> dict:
        """Follow a running session of the runs folder: the one without a namespace, or ``namespace``'s."""
        run = run or current_run(self.runs_root, namespace=namespace)
        if run is None:
            where = f" in namespace {namespace}" if namespace else ""
            raise LiveError(f"no running session{where} in {self.runs_root} (start one, or pelea run in this folder)")
        self.detach()
        self.link = SessionLink(run)
        return run

    def stop(self) -> str:
        """End the session the way Ctrl-C does: SIGINT to its launcher, which stops every node."""
        run = self.link.run if self.link else current_run(self.runs_root)
        if run is None:
            raise LiveError("no running session to stop")
        pid = int(run["pid"])
        if not _is_pelea_run(pid):  # ended (its number perhaps another process's now)
            raise LiveError(f"the session {run['session']} has already ended; nothing to stop")
        os.kill(pid, signal.SIGINT)
        if self.process is not None and self.process.pid == pid:
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                pass
        return f"stopped the session {run['session']}"

    def detach(self) -> None:
        if self.link is not None:
            self.link.close()
            self.link = None

    def close(self) -> None:
        """The editor stops: its own session stops with it."""
        self.detach()
        if self.process is not None and self.process.poll() is None:
            os.kill(self.process.pid, signal.SIGINT)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()

    def _log_tail(self) -> str:
        lines = self.log.read_text(errors="replace").strip().splitlines() if self.log else []
        return " / ".join(lines[-3:]) or "no output"


def _is_pelea_run(pid: int) -> bool:
    try:
        command = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return False
    return b"run" in command and any(b"pelea" in part for part in command)
