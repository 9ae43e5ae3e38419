"""One run of the architecture, from the user's terminal: start, follow, stop.

``pelea run`` lands here: the nodes start as separate processes, the observer
prints the timeline and writes the trace, and whatever happens — goal, no plan,
a dead node, a time-out, Ctrl-C — every node is stopped before it returns.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from pelea_py.app.injection import Injection, Injector
from pelea_py.app.launcher import Launcher, RunConfig, choose_domain_id
from pelea_py.core.trace import exit_cause
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.ros.node import ros_environment
from pelea_py.ros.seal import read_secret

EXIT_USAGE = 2
EXIT_GOAL, EXIT_FAILED, EXIT_TIMEOUT, EXIT_NODE_DIED, EXIT_REJECTED, EXIT_INTERRUPTED = 0, 1, 3, 4, 5, 130
#: The run folder's disk is full: the trace cannot be kept, so the session is stopped.
EXIT_DISK_FULL = 6
#: A split run's other side has been silent for too long (the link to the robot's host is lost).
EXIT_LINK_LOST = 7
#: How each outcome monitoring announces ends ``pelea run`` (2 is a model, catalogue or usage
#: error found before any node started).
EXIT_BY_OUTCOME = {"goal-reached": EXIT_GOAL, "rejected": EXIT_REJECTED}
#: What each exit code of ``pelea run`` says, in the words the README uses (the editor shows it).
EXIT_MEANINGS = {
    EXIT_GOAL: "the goals hold", EXIT_FAILED: "no plan (or it gave up replanning)",
    EXIT_USAGE: "the model, a catalogue or an argument is wrong: nothing started", EXIT_TIMEOUT: "its time-out",
    EXIT_NODE_DIED: "a node died too often, or could not start", EXIT_REJECTED: "an action could not be given to the robot",
    EXIT_DISK_FULL: "the run folder's disk is full", EXIT_LINK_LOST: "the other host was silent too long",
    EXIT_INTERRUPTED: "stopped (Ctrl-C, or Stop)",
}


def exit_meaning(code: int) -> str:
    """``pelea run``'s exit code in words (a signal's number as the shell gives it)."""
    if code < 0:
        return f"killed by signal {-code}"
    return EXIT_MEANINGS.get(code, "an unexpected end")


def robot_topics(config: RunConfig) -> tuple[tuple[str, str], ...]:
    """The typed sensor topics of a ROS 2 robot's catalogue (``--robot``), to record; none for the simulated one."""
    path = config.settings.get("sim_robot", {}).get("robot_catalogue", "")
    if not path or "sim_robot" not in config.nodes_here():
        return ()
    from pelea_py.core.robot_catalogue import RobotCatalogue

    return tuple(dict.fromkeys((rule.topic, rule.type) for rule in RobotCatalogue(path).sensors))


def run_session(
    config: RunConfig,
    runs_root: Path,
    timeout: float = 300.0,
    injections: Sequence[Injection] = (),
    max_restarts: int = 3,
    echo: Callable[[str], None] = print,
) -> int:
    split = config.split
    domain_id = choose_domain_id(split.domain_id() if split else None)
    peer = split.peer if split else ""
    os.environ.update(ros_environment(domain_id, log_dir=config.run_dir / "ros-log", peer=peer))  # before rclpy
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions

    from pelea_py.app.observer import Observer

    interrupted: list[int] = []
    previous = {s: signal.signal(s, lambda number, _: interrupted.append(number)) for s in (signal.SIGINT, signal.SIGTERM)}
    launcher = Launcher(config, domain_id, max_restarts)
    current = None
    observer: Observer | None = None
    where = f", namespace {config.namespace}" if config.namespace else ""
    reach = f"{split.side} side, this host and {split.peer} only" if split else "localhost only"
    echo(f"run {config.name}: folder {config.run_dir} (ROS_DOMAIN_ID={domain_id}{where}, {reach})")
    try:
        # The nodes first: each takes a second or more to start, the trace a tenth of one, and
        # monitoring starts the session only once the trace has matched every topic.
        try:
            launcher.start(runs_root)
            current = launcher.write_current_run(runs_root, config.objects)
        except OSError as error:  # a full disk: the parameters or the run's file cannot be written
            echo(f"FAILED: cannot write the run folder {config.run_dir} ({error.strerror or error}): nothing started")
            return EXIT_DISK_FULL
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        info = UseCaseInfo.load(config.usecase) if config.usecase else None
        observer = Observer(config.run_dir / "trace.jsonl", config.session, read_secret(config.secret_file), echo,
                            Injector(list(injections), info), namespace=config.namespace, split=split,
                            robot_topics=robot_topics(config))
        executor = EventsExecutor()  # the C++ one: the trace hears every message for less CPU, beside the nodes
        executor.add_node(observer)
        try:
            code = _follow(executor, observer, launcher, timeout, interrupted, echo)
        finally:
            executor.remove_node(observer)
    finally:
        launcher.stop()
        if current is not None:
            current.unlink(missing_ok=True)
        if observer is not None:
            observer.close()
            observer.destroy_node()
        rclpy.try_shutdown()
        for number, handler in previous.items():
            signal.signal(number, handler)
    echo(f"trace: {config.run_dir / 'trace.jsonl'}")
    return code


def _follow(executor, observer, launcher: Launcher, timeout: float, interrupted: list[int], echo) -> int:
    deadline = time.monotonic() + timeout
    ready = launcher.config.run_dir / "trace-ready"
    while True:
        executor.spin_once(timeout_sec=0.05)
        if not ready.exists() and observer.matched_everything():
            ready.touch()  # monitoring starts the session only now: the trace sees every message
        if observer.refused:
            echo(f"FAILED: {observer.refused}")
            return EXIT_USAGE
        if observer.disk_trouble:
            echo(f"FAILED: {observer.disk_trouble}: the session is stopped (free some space and run it again)")
            return EXIT_DISK_FULL
        if observer.outcome is not None:
            _drain(executor, observer)  # messages still on their way (or queued behind a flood) when the outcome came
            observer.say_outcome()
            code = EXIT_BY_OUTCOME.get(observer.outcome["outcome"], EXIT_FAILED)
            for injection in observer.injector.pending:  # asked for, never tested: not a success
                echo(f"FAILED: --inject-after {injection.after.text()} never matched a dispatched step; "
                     f"{injection.event.name} was not injected")
                code = code or EXIT_FAILED
            return code
        if observer.stalled is not None:
            _unstall(observer, launcher)
        if observer.link_gone:
            stopped = "the session is stopped" if observer.side == "server" else "the robot is stopped"
            echo(f"FAILED: {observer.link_gone}: {stopped}")
            return EXIT_LINK_LOST
        if interrupted:
            echo("interrupted: stopping every node")
            return EXIT_INTERRUPTED
        for name, code in launcher.dead_nodes().items():
            if not launcher.may_restart(name, code):
                echo(f"FAILED: node {name} {exit_cause(code)}{launcher.why_not_restarted(name, code)}"
                     + "".join(f"\n{line}" for line in launcher.log_tail(name).splitlines()))
                return EXIT_NODE_DIED
            count = launcher.restart_node(name)
            try:
                launcher.update_current_run()
            except OSError as error:  # pelea status shows the old pids: the session itself goes on
                echo(f"warning: could not update {launcher.current_run} ({error.strerror or error})")
            observer.note_restart(name, code, count, launcher.processes[name].pid)
        if time.monotonic() > deadline:
            echo(f"FAILED: no outcome within {timeout:g} s")
            return EXIT_TIMEOUT


def _unstall(observer, launcher: Launcher) -> None:
    """A node of this host that has stopped hearing is stopped, and so restarted (its memory resumes it);
    one of the other host's is named, for that host to act on."""
    stall, waited = observer.stalled
    observer.stalled = None
    observer.stalls.restarted(stall.node, observer.session_time())  # said once: it has its time to come back
    if stall.node in launcher.processes and launcher.processes[stall.node].poll() is None:
        observer.note_stall(stall, waited, f"restarting {stall.node}")
        launcher.stop_node(stall.node)
    else:
        observer.note_stall(stall, waited, "it runs on the other host")


def _drain(executor, observer, quiet: float = 0.3, limit: float = 15.0) -> None:
    """Spin until the trace has heard nothing of the session for ``quiet`` seconds (at most ``limit``): everything the
    nodes sent before the outcome is in the trace, even when a flood had put the trace behind.

    While strangers' messages fill the trace's readers, DDS refuses the session's samples there and
    their writers offer them again at their next heartbeat; a reader delivers a writer's samples in
    order, so one refused sample holds back every later one of its writer. After a flood of strangers'
    messages (:class:`pelea_py.core.flood.FloodGauge`; a neighbouring run's traffic is none), the drain
    therefore also lasts :data:`REDELIVERY` seconds past its last message (the run's trace lost the last
    results of a session otherwise).
    """
    until = time.monotonic() + limit
    while time.monotonic() < until and not drained(observer, quiet, time.monotonic()):
        executor.spin_once(timeout_sec=0.02)


#: Seconds a writer may take to offer again what a full reader refused: Fast DDS's writers send a
#: heartbeat every 3 s by default, and the reader asks for what it lacks on the next one.
REDELIVERY = 3.5


def drained(observer, quiet: float, now: float) -> bool:
    """Whether the trace has heard everything the session sent: quiet for ``quiet`` s, and a flood over for long
    enough that every writer has offered again what the trace's readers refused while they were full."""
    flooded = observer.flood.last
    return now - observer.last_heard >= quiet and (flooded is None or now - flooded >= REDELIVERY)
