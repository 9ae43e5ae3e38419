"""The ``pelea`` command: compile use cases, run them, and talk to a running system.

PyPI has no ``ros2`` CLI, so ``pelea status`` and ``pelea echo`` stand in for
``ros2 topic echo`` and friends, on the run's private, localhost-only domain.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import yaml

from compiler import ModelError, compile_file
from compiler.output import write_outputs
from compiler.pipeline import TARGETS

EXIT_USAGE = 2


def _runs_root(args: argparse.Namespace) -> Path:
    root = Path(args.runs_dir or os.environ.get("PELEA_RUNS_DIR", "runs")).resolve()
    root.mkdir(parents=True, exist_ok=True)
    return root


def _fail(message: str) -> int:
    print(message, file=sys.stderr)
    return EXIT_USAGE


def _compile(args: argparse.Namespace) -> int:
    try:
        compiled = compile_file(args.model, target=args.target, problem=args.problem)
        written = write_outputs(Path(args.output), compiled.files)
    except ModelError as error:
        return _fail(str(error))
    except OSError as error:
        return _fail(f"{args.output}: cannot write the output: {error.strerror}")
    kept = sorted(set(compiled.files) - set(written))
    print(f"{args.model}: {args.target} target -> {args.output}/ ({', '.join(written)})")
    if kept:
        print(f"kept your edited {', '.join(kept)} (delete them to regenerate)")
    return 0


def _settings(pairs: list[str]) -> dict[str, dict]:
    """``--set sim_robot.fail_once=correct-pose`` -> {"sim_robot": {"fail_once": "correct-pose"}}."""
    settings: dict[str, dict] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        node, dot, name = key.partition(".")
        if not (sep and dot and node and name):
            raise ValueError(f"--set takes NODE.PARAMETER=VALUE, got '{pair}'")
        settings.setdefault(node, {})[name] = yaml.safe_load(value) if value else ""
    return settings


def _run(args: argparse.Namespace) -> int:
    from pelea_py.launcher import NODES, LaunchError, pddl_config, scenario_config
    from pelea_py.messages import RobotEvent
    from pelea_py.pddl_input import PddlInputError
    from pelea_py.session import Injection, run_session

    if bool(args.scenario) == bool(args.domain or args.problem) or bool(args.domain) != bool(args.problem):
        return _fail("pelea run: give a scenario name (or model .xml), or both --domain and --problem")
    try:
        settings = _settings(args.set or [])
        unknown = sorted(set(settings) - set(NODES))
        if unknown:
            return _fail(f"pelea run: --set names unknown node '{unknown[0]}' (nodes: {', '.join(NODES)})")
        root = _runs_root(args)
        if args.scenario:
            config = scenario_config(args.scenario, root, target=args.target)
        else:
            config = pddl_config(Path(args.domain), Path(args.problem), root)
    except (ModelError, LaunchError, PddlInputError, ValueError) as error:
        return _fail(str(error))
    config.settings = settings
    injections = [Injection(action, RobotEvent(event.split()[0], event.split()[1:])) for action, event in args.inject_after or []]
    return run_session(config, root, timeout=args.timeout, injections=injections, max_restarts=args.max_restarts)


def _current_run(args: argparse.Namespace) -> dict | None:
    path = _runs_root(args) / "current-run.json"
    if not path.is_file():
        return None
    return json.loads(path.read_text())


def _ros_context(run: dict):
    from pelea_py.ros import ros_environment

    os.environ.update(ros_environment(int(run["domain_id"])))
    import rclpy

    rclpy.init()
    return rclpy


def _inject(args: argparse.Namespace) -> int:
    from pelea_py.usecase import UnknownEventError, UseCaseInfo

    run = _current_run(args)
    if run is None:
        return _fail("pelea inject: no running session found (start one with 'pelea run')")
    info = UseCaseInfo.load(run["usecase"]) if run.get("usecase") else UseCaseInfo.plain("pddl")
    try:
        info.event(args.event).bind(args.args)
    except UnknownEventError as error:
        return _fail(f"pelea inject: {error}; nothing published")
    unknown = [a for a in args.args if a not in run["objects"]]
    if unknown:
        return _fail(f"pelea inject: '{unknown[0]}' is not an object of the running problem; nothing published")
    from std_msgs.msg import String

    from pelea_py.messages import RobotEvent, encode
    from pelea_py.ros import qos_for

    rclpy = _ros_context(run)
    try:
        node = rclpy.create_node("pelea_inject")
        publisher = node.create_publisher(String, "/robot/events", qos_for("/robot/events"))
        if not _wait_for_robot(rclpy, node, publisher, "/robot/events", timeout=10.0):
            return _fail("pelea inject: the simulated robot is not listening on /robot/events; nothing published")
        publisher.publish(String(data=encode(RobotEvent(args.event, list(args.args)), run["session"], 1)))
        publisher.wait_for_all_acked(rclpy.duration.Duration(seconds=2))
        print(f"published {args.event} {' '.join(args.args)} to /robot/events")
        return 0
    finally:
        rclpy.try_shutdown()


def _wait_for_robot(rclpy, node, publisher, topic: str, timeout: float) -> bool:
    """Until sim_robot, and every other listener discovery knows of, is matched to ``publisher``.

    Events are not latched (a restarted robot must not replay an old one), so a
    message sent before the robot matched would be lost.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        listeners = node.get_subscriptions_info_by_topic(topic)
        robot_listens = any(info.node_name == "sim_robot" for info in listeners)
        if robot_listens and publisher.get_subscription_count() >= len(listeners):
            return True
    return False


def _listen(args: argparse.Namespace, topic: str, count: int, timeout: float, show) -> int:
    run = _current_run(args)
    if run is None:
        return _fail("no running session found (start one with 'pelea run')")
    from std_msgs.msg import String

    from pelea_py.messages import TOPICS
    from pelea_py.ros import qos_for

    if topic not in TOPICS:
        return _fail(f"unknown topic '{topic}' (topics: {', '.join(TOPICS)})")
    rclpy = _ros_context(run)
    received: list[str] = []
    try:
        node = rclpy.create_node("pelea_echo")
        node.create_subscription(String, topic, lambda m: received.append(m.data), qos_for(topic))
        deadline = time.monotonic() + timeout
        shown = 0
        while time.monotonic() < deadline and (count <= 0 or shown < count):
            rclpy.spin_once(node, timeout_sec=0.1)
            while received and (count <= 0 or shown < count):
                show(received.pop(0))
                shown += 1
        return 0 if shown else _fail(f"nothing on {topic} within {timeout:g} s")
    except KeyboardInterrupt:
        return 0
    finally:
        rclpy.try_shutdown()


def _status(args: argparse.Namespace) -> int:
    def show(text: str) -> None:
        body = json.loads(text)["body"]
        outcome = f" outcome={body['outcome']}" if body["outcome"] else ""
        print(f"phase={body['phase']} plan={body['plan_id']} next={body['next_index']} "
              f"replans={body['replans']}{outcome} {body['message']}")

    return _listen(args, "/pelea/status", 1, args.timeout, show)


def _echo(args: argparse.Namespace) -> int:
    return _listen(args, args.topic, args.count, args.timeout, print)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pelea", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    compile_cmd = commands.add_parser("compile", help="compile a use-case model (XML) into PDDL")
    compile_cmd.add_argument("model", help="the use-case model file (.xml)")
    compile_cmd.add_argument("-o", "--output", required=True, help="output folder")
    compile_cmd.add_argument("--target", choices=TARGETS, default="numeric", help="PDDL flavour (default: numeric)")
    compile_cmd.add_argument("--problem", help="compile only this problem of the model")
    compile_cmd.set_defaults(handler=_compile)

    run = commands.add_parser("run", help="run a scenario (or a PDDL pair) on the simulated robot")
    run.add_argument("scenario", nargs="?", help="a shipped scenario name or a model .xml")
    run.add_argument("--domain", help="a PDDL domain file (with --problem)")
    run.add_argument("--problem", help="a PDDL problem file (with --domain)")
    run.add_argument("--target", choices=TARGETS, default="numeric", help="compile a scenario for this target")
    run.add_argument("--timeout", type=float, default=300.0, help="give up after this many seconds")
    run.add_argument("--max-restarts", type=int, default=3, metavar="N",
                     help="restart a node that dies mid-session up to N times (default 3; 0: a death ends the run)")
    run.add_argument("--inject-after", nargs=2, action="append", metavar=("ACTION", "EVENT"),
                     help='inject EVENT (e.g. "patient-left p1") when ACTION is first dispatched')
    run.add_argument("--set", action="append", metavar="NODE.PARAM=VALUE", help="override a node parameter")
    run.set_defaults(handler=_run)

    for sub in (run,):
        sub.add_argument("--runs-dir", help="where run folders go (default ./runs or $PELEA_RUNS_DIR)")

    inject = commands.add_parser("inject", help="publish an exogenous event to the running system")
    inject.add_argument("event")
    inject.add_argument("args", nargs="*")
    inject.set_defaults(handler=_inject)

    status = commands.add_parser("status", help="show the running session's status")
    status.add_argument("--timeout", type=float, default=5.0)
    status.set_defaults(handler=_status)

    echo = commands.add_parser("echo", help="print the messages on a topic of the running system")
    echo.add_argument("topic")
    echo.add_argument("--count", type=int, default=0, help="stop after N messages (default: until Ctrl-C)")
    echo.add_argument("--timeout", type=float, default=3600.0)
    echo.set_defaults(handler=_echo)

    for sub in (inject, status, echo):
        sub.add_argument("--runs-dir", help="where the running session's folder is (default ./runs)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
