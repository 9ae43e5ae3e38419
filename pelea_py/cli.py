"""The ``pelea`` command: compile use cases, run them, and talk to a running system.

PyPI has no ``ros2`` CLI, so ``pelea status`` and ``pelea echo`` stand in for
``ros2 topic echo`` and friends, on the run's private, localhost-only domain.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any, NoReturn

from compiler import ModelError
from compiler.output import write_outputs
from compiler.pipeline import TARGETS
from pelea_py.app.sides import SIDES, Split
from pelea_py.core import topics
from pelea_py.errors import PeleaError

EXIT_USAGE = 2


class UsageError(PeleaError):
    """A command-line value pelea cannot use: said in one line, nothing started."""


class _Parser(argparse.ArgumentParser):
    """argparse, with a wrong value said in one line (no usage block above it), exit 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _seconds(text: str) -> float:
    """A number of seconds above 0, finite (``-5``, ``0``, ``nan``, ``1e309`` are no time-out)."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds above 0")
    return value


def _count(text: str) -> int:
    """A whole number from 0."""
    if not (text.isascii() and text.isdigit() and len(text) <= 9):
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number from 0")
    return int(text)


def _namespace(text: str) -> str:
    """A ROS namespace (``room1``, ``/care_home/room1``), as the absolute name the nodes get."""
    from pelea_py.app.runs import as_namespace

    namespace = as_namespace(text)
    if namespace is None:
        raise argparse.ArgumentTypeError(f"'{text}' is not a ROS namespace (letters, digits and _, "
                                         "starting with a letter; / between levels)")
    return namespace


def _port(text: str) -> int:
    """A TCP port, 1 to 65535, or 0 for a free one."""
    if not (text.isascii() and text.isdigit() and int(text) <= 65535):
        raise argparse.ArgumentTypeError(f"'{text}' is not a port (1 to 65535, or 0 for a free one)")
    return int(text)


def _runs_root(args: argparse.Namespace) -> Path:
    """The runs folder, made if need be: one that cannot be a folder of ours is a usage error."""
    given = args.runs_dir or os.environ.get("PELEA_RUNS_DIR", "runs")
    root = Path(given).resolve()
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"--runs-dir {given}: cannot be a runs folder ({error.strerror})") from None
    if not os.access(root, os.W_OK | os.X_OK):
        raise UsageError(f"--runs-dir {given}: cannot write there")
    return root


def _fail(message: str) -> int:
    print(message, file=sys.stderr)
    return EXIT_USAGE


def _warn(warnings: list[str]) -> None:
    for warning in dict.fromkeys(warnings):  # once each, in order, though both targets said it
        print(warning, file=sys.stderr)


def _said_at(warning: str, said: list[str]) -> bool:
    """Whether a warning at the same FILE:LINE was said (the other target's plan, its counters aside)."""
    where = warning.split(": warning:", 1)[0]
    return any(w.split(": warning:", 1)[0] == where for w in said)


def _compile(args: argparse.Namespace) -> int:
    from pelea_py.app.preflight import Catalogues, PreflightError, check_model, find_catalogues, model_path

    if not args.output.strip():
        return _fail("pelea compile: -o needs a folder name (it is not written into the current folder)")
    try:
        model = model_path(args.model)
        catalogues = Catalogues()
        if args.catalogue:
            catalogues = find_catalogues(model, "", Path(args.catalogue), {})
        checked = check_model(model, args.target, args.problem, catalogues)
        written = write_outputs(Path(args.output), checked.compiled.files)
    except (ModelError, PreflightError) as error:
        return _fail(str(error))
    except OSError as error:
        return _fail(f"{args.output}: cannot write the output: {error.strerror}")
    _warn(checked.warnings)
    kept = sorted(set(checked.compiled.files) - set(written))
    print(f"{args.model}: {args.target} target -> {args.output}/ ({', '.join(written)})")
    if kept:
        print(f"kept your edited {', '.join(kept)} (delete {'it' if len(kept) == 1 else 'them'} to regenerate)")
    return 0


def _check(args: argparse.Namespace) -> int:
    """Every check ``pelea run`` makes, for one target or both, without writing or starting anything."""
    from compiler.reader import read_model

    if args.domain:
        if args.model or not args.problem:
            return _fail("pelea check: --domain takes --problem (a PDDL file) and no model")
        return _check_pddl_pair(args)
    if not args.model:
        return _fail("pelea check: give a model .xml or a shipped scenario's name (or --domain D --problem P)")
    if args.model.lower().endswith(".pddl"):
        return _fail(f"{args.model}: a PDDL file, not a use-case model: check a pair with "
                     "pelea check --domain D.pddl --problem P.pddl")
    from pelea_py.app.preflight import PreflightError, check_goals_reachable, check_model, find_catalogues, model_path

    targets = [args.target] if args.target else list(TARGETS)
    try:
        model = model_path(args.model)
        catalogues = find_catalogues(model, read_model(model).name, _path(args.catalogue), {})
        warnings: list[str] = []
        compiled = []
        for target in targets:
            checked = check_model(model, target, args.problem, catalogues)
            warnings += checked.warnings
            compiled.append(checked.compiled)
    except (ModelError, PreflightError) as error:
        return _fail(str(error))
    if args.robot:
        from pelea_py.app.preflight import check_robot_catalogue
        from pelea_py.core.usecase import UseCaseInfo

        try:
            check_robot_catalogue(Path(args.robot), UseCaseInfo.parse(compiled[0].files["usecase.yaml"]),
                                  catalogues.high_to_low)
        except PreflightError as error:
            return _fail(str(error))
    _warn(warnings)  # before a goal no plan reaches: a warning may say why
    planned: list[str] = []
    try:
        for each in compiled:
            found = check_goals_reachable(each, recoveries=each is compiled[0])  # events played once
            planned += [w for w in found if not _said_at(w, planned)]
    except ModelError as error:
        return _fail(str(error))
    _warn(planned)
    count = len(dict.fromkeys(warnings + planned))
    robot = f"; robot catalogue {args.robot}" if args.robot else ""
    print(f"{model}: no errors, {count} warning(s) ({' and '.join(targets)}; {catalogues.describe()}{robot})")
    return 0


def _check_pddl_pair(args: argparse.Namespace) -> int:
    """``pelea run``'s checks of a PDDL pair, then the problem planned once: a goal no plan reaches is
    an error at the problem's (:goal line, before any node starts."""
    from pelea_py.app.launcher import LaunchError, check_pddl_pair
    from pelea_py.app.preflight import GOAL_PROOF_SECONDS, Catalogues, PreflightError, find_catalogues
    from pelea_py.core.pddl_input import PddlInputError, domain_mismatch
    from pelea_py.planners.kairos import unreachable_goal

    domain, problem = Path(args.domain), Path(args.problem)
    try:
        catalogues = find_catalogues(domain, "", _path(args.catalogue), {}) if args.catalogue else Catalogues()
        check_pddl_pair(domain, problem, catalogues)
    except (LaunchError, PddlInputError, PreflightError, ValueError) as error:
        return _fail(str(error))
    mismatch = domain_mismatch(args.domain, args.problem)
    warnings = [f"{mismatch[0]}: warning: {mismatch[1]}: planned for the domain given, as planners do"] if mismatch else []
    _warn(warnings)
    text = problem.read_text(encoding="utf-8", errors="replace")
    why = unreachable_goal(domain.read_text(encoding="utf-8", errors="replace"), text, GOAL_PROOF_SECONDS)
    if why is not None:
        line = next((n for n, row in enumerate(text.splitlines(), 1) if "(:goal" in row.lower()), 1)
        return _fail(f"{problem}:{line}: no plan can reach the goal: {why}")
    print(f"{problem}: no errors, {len(warnings)} warning(s) (domain {domain}; {catalogues.describe()})")
    return 0


def _path(text: str | None) -> Path | None:
    return Path(text) if text else None


def _settings(pairs: list[str]) -> tuple[dict[str, dict], dict[str, Path]]:
    """``--set sim_robot.fail_once=correct-pose`` -> {"sim_robot": {"fail_once": "correct-pose"}}.

    Each key is checked against the nodes' declared parameters and its value given their type.
    A catalogue set this way is returned apart, so that it is checked like any other.
    """
    from pelea_py.ros.parameters import parse_setting

    settings: dict[str, dict] = {}
    catalogues: dict[str, Path] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        node, dot, name = key.partition(".")
        if not (sep and dot and node and name):
            raise ValueError(f"--set takes NODE.PARAMETER=VALUE, got '{pair}'")
        parsed = parse_setting(node, name, value)  # read as the parameter's declared type, not guessed
        if name == "catalogue":
            if parsed:  # an empty one: identity, as the parameter's default
                catalogues["high_to_low" if node == "high_to_low" else "low_to_high"] = Path(parsed)
            continue
        settings.setdefault(node, {})[name] = parsed
    return settings, catalogues


def _run(args: argparse.Namespace) -> int:
    from pelea_py.app.injection import check_injections, parse_injections
    from pelea_py.app.launcher import LaunchError, pddl_config, scenario_config
    from pelea_py.app.preflight import Catalogues, PreflightError, check_scenario, find_catalogues, object_types
    from pelea_py.app.session import run_session
    from pelea_py.core.pddl_input import PddlInputError, domain_mismatch
    from pelea_py.core.usecase import UseCaseInfo
    from pelea_py.ros.seal import read_secret

    split_options = {"--peer": args.peer, "--key": args.key, "--session": args.session}
    if args.side and not all(split_options.values()):
        missing = ", ".join(name for name, value in split_options.items() if not value)
        return _fail(f"pelea run: --side {args.side} needs {missing} (the same session and key on both hosts)")
    if not args.side and any(split_options.values()):
        return _fail(f"pelea run: {', '.join(n for n, v in split_options.items() if v)} only with --side server|robot")
    split, key = None, b""
    if args.side:  # before anything is made: a bad key or session leaves no run folder behind
        try:
            split = Split(args.side, args.peer, Path(args.key), args.session)
            key = read_secret(split.key)
            split.refuse_used(_runs_root(args))
        except PeleaError as error:
            return _fail(str(error))
    if args.domain:
        if args.scenario or not args.problem:
            return _fail("pelea run: --domain takes --problem (a PDDL file) and no scenario")
    elif not args.scenario:
        return _fail("pelea run: give a scenario name or a model .xml (or --domain D --problem P)")
    try:
        settings, overrides = _settings(args.set or [])
        if args.robot:  # the ros driver, with this robot catalogue (read by the node from its own host)
            settings.setdefault("sim_robot", {}).update(driver="ros", robot_catalogue=str(Path(args.robot).resolve()))
            settings.setdefault("monitoring", {}).setdefault("stop_on_event", True)  # its goal is cancelled
        injections = parse_injections(args.inject_after or [])
        root = _runs_root(args)
        if args.domain:
            catalogues = Catalogues()
            if args.catalogue or overrides:
                catalogues = find_catalogues(Path(args.domain), "", _path(args.catalogue), overrides)
            check_injections(injections, UseCaseInfo.plain("pddl"), {})  # a PDDL pair has no events
            config = pddl_config(Path(args.domain), Path(args.problem), root, catalogues, settings)
            mismatch = domain_mismatch(args.domain, args.problem)
            _warn([f"{mismatch[0]}: warning: {mismatch[1]}: planned for the domain given, as planners do"] if mismatch else [])
        else:
            checked = check_scenario(args.scenario, args.target, args.problem, _path(args.catalogue), overrides)
            actions = {name: len(spec.robot_parameters) for name, spec in checked.info.actions.items()}
            actions.update(dict.fromkeys(checked.info.bookkeeping, 0))
            check_injections(injections, checked.info, object_types(checked.compiled.model, args.problem), actions)
            if settings.get("sim_robot", {}).get("driver") == "ros":
                _check_ros_robot(settings, checked.info, checked.catalogues.high_to_low, injections)
            config = scenario_config(checked, root, settings)
            _warn(checked.warnings)
            print(checked.catalogues.describe())
    except (ModelError, LaunchError, PddlInputError, PreflightError, ValueError) as error:
        return _fail(str(error))
    config.namespace = args.namespace or ""
    if split is not None:
        try:
            config.use_split(split, key, root)
        except PeleaError as error:
            return _fail(str(error))
    return run_session(config, root, timeout=args.timeout, injections=injections, max_restarts=args.max_restarts)


def _check_ros_robot(settings: dict[str, dict], info: Any, high_to_low: Path | None, injections: list) -> None:
    """A run on a ROS 2 robot: its robot catalogue is good for this use case, and nothing is injected
    (a real robot's sensors see events for themselves)."""
    from pelea_py.app.preflight import PreflightError, check_robot_catalogue

    path = settings["sim_robot"].get("robot_catalogue", "")
    if not path:
        raise PreflightError("pelea run: the ros driver needs a robot catalogue: --robot FILE (docs/robots.md)")
    if injections or "fail_once" in settings["sim_robot"] or "delay_once" in settings["sim_robot"]:
        raise PreflightError("pelea run: --inject-after, fail_once and delay_once script the simulated robot; a ROS 2 "
                             "robot's own sensors and servers say what happens")
    check_robot_catalogue(Path(path), info, high_to_low)


def _serve(args: argparse.Namespace) -> int:
    from pelea_py.app.serve import DayError, read_day, serve

    try:
        day = read_day(Path(args.day))
    except DayError as error:
        return _fail(str(error))
    return serve(day, _runs_root(args), args.timeout)


def _pair(args: argparse.Namespace) -> int:
    from pelea_py.ros.seal import make_key

    try:
        path = make_key(Path(args.key))
    except PeleaError as error:
        return _fail(str(error))
    print(f"{path}: a new key (owner-only). Copy it to the other host (scp keeps it yours); give both sides "
          f"--key {path.name} and the same --session")
    return 0


def _current_run(args: argparse.Namespace) -> dict | None:
    """The live run (a stale or corrupt current-run.json is no run)."""
    from pelea_py.app.runs import current_run

    return current_run(_runs_root(args), namespace=args.namespace or "")


def _wire(run: dict, name: str):
    """This CLI process's voice in the run: the run's secret read from its folder (owner-only)."""
    from pelea_py.ros.envelope import SessionWire
    from pelea_py.ros.seal import SECRET_NAME, read_secret

    return SessionWire(str(run["session"]), read_secret(Path(run["run_dir"]) / SECRET_NAME), name)


def _ros_context(run: dict):
    from pelea_py.ros.node import ros_environment

    # A split run's other host too: an event for its robot must reach the robot's computer.
    os.environ.update(ros_environment(int(run["domain_id"]), log_dir=Path(run["run_dir"]) / "ros-log",
                                      peer=str(run.get("peer") or "")))
    import rclpy

    rclpy.init()
    return rclpy


def _inject(args: argparse.Namespace) -> int:
    from pelea_py.core.usecase import UnknownEventError, UseCaseInfo

    run = _current_run(args)
    if run is None:
        return _fail("pelea inject: no running session found (start one with 'pelea run')")
    info = UseCaseInfo.load(run["usecase"]) if run.get("usecase") else UseCaseInfo.plain("pddl")
    try:
        info.event(args.event).check_objects(args.args, run["objects"])
    except UnknownEventError as error:
        return _fail(f"pelea inject: {error}; nothing published")
    from std_msgs.msg import String

    from pelea_py.core.payloads import RobotEvent
    from pelea_py.ros.qos import qos_for
    from pelea_py.ros.seal import SecretError

    try:
        wire = _wire(run, "pelea_inject")
    except SecretError as error:
        return _fail(f"pelea inject: {error}; nothing published")
    rclpy = _ros_context(run)
    try:
        node = rclpy.create_node("pelea_inject", namespace=run.get("namespace") or None)
        publisher = node.create_publisher(String, topics.ros_name(topics.ROBOT_EVENTS), qos_for(topics.ROBOT_EVENTS))
        if not _wait_for_robot(rclpy, node, publisher, topics.ROBOT_EVENTS, timeout=10.0):
            return _fail("pelea inject: the simulated robot (or the run's trace) is not listening on /robot/events; "
                         "nothing published")
        publisher.publish(String(data=wire.encode(topics.ROBOT_EVENTS, RobotEvent(args.event, list(args.args)))))
        if not publisher.wait_for_all_acked(rclpy.duration.Duration(seconds=10)):
            return _fail(f"pelea inject: {args.event} was sent but not acknowledged by every listener within 10 s "
                         "(a flood?); it may be lost")
        print(f"published {args.event} {' '.join(args.args)} to /robot/events")
        return 0
    finally:
        rclpy.try_shutdown()


def _wait_for_robot(rclpy, node, publisher, topic: str, timeout: float) -> bool:
    """Until sim_robot and the run's trace (its observer), and every other listener discovery knows
    of, are matched to ``publisher``.

    Events are not latched (a restarted robot must not replay an old one), so a
    message sent before the robot matched would be lost — and one sent before the
    observer matched would be missing from the timeline and the trace.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        listeners = node.get_subscriptions_info_by_topic(publisher.topic_name)  # under the session's namespace
        names = {info.node_name for info in listeners}
        if {"sim_robot", "pelea_observer"} <= names and publisher.get_subscription_count() >= len(listeners):
            return True
    return False


def _listen(args: argparse.Namespace, topic: str, count: int, timeout: float, show) -> int:
    run = _current_run(args)
    if run is None:
        return _fail(f"pelea {args.command}: no running session found (start one with 'pelea run')")
    from std_msgs.msg import String

    from pelea_py.core.codec import MessageError
    from pelea_py.core.topics import TOPICS, ros_name
    from pelea_py.ros.qos import reader_qos
    from pelea_py.ros.seal import SecretError

    if topic not in TOPICS:
        return _fail(f"pelea {args.command}: unknown topic '{topic}' (topics: {', '.join(TOPICS)})")
    try:
        wire = _wire(run, "pelea_echo")
    except SecretError as error:
        return _fail(str(error))
    rclpy = _ros_context(run)
    from rclpy.executors import ExternalShutdownException

    received: list[str] = []
    try:
        node = rclpy.create_node("pelea_echo", namespace=run.get("namespace") or None)
        node.create_subscription(String, ros_name(topic), lambda m: received.append(m.data), reader_qos(topic))
        deadline = time.monotonic() + timeout
        shown = 0
        while time.monotonic() < deadline and (count <= 0 or shown < count):
            rclpy.spin_once(node, timeout_sec=0.1)
            while received and (count <= 0 or shown < count):
                text = received.pop(0)
                try:
                    wire.decode(topic, text)
                except MessageError as error:  # a stranger's or a forged one: never shown as the session's
                    print(f"# rejected ({error}): {text[:200]}", file=sys.stderr)
                    continue
                show(text)
                shown += 1
        return 0 if shown else _fail(f"pelea {args.command}: nothing on {topic} within {timeout:g} s")
    except (KeyboardInterrupt, ExternalShutdownException):  # Ctrl-C, or SIGTERM (rclpy's handler): a normal end
        return 0
    finally:
        rclpy.try_shutdown()


def _status(args: argparse.Namespace) -> int:
    def show(text: str) -> None:
        body = json.loads(text)["body"]
        outcome = f" outcome={body['outcome']}" if body["outcome"] else ""
        step = f" step={body['next_index'] + 1}" if body["phase"] == "executing" else ""  # numbered as the plan prints
        print(f"phase={body['phase']} plan={body['plan_id']}{step} replans={body['replans']}{outcome} {body['message']}")

    return _listen(args, topics.STATUS, 1, args.timeout, show)


def _echo(args: argparse.Namespace) -> int:
    return _listen(args, args.topic, args.count, args.timeout, print)


def _edit(args: argparse.Namespace) -> int:
    """Serve the editor for one model (a new use case without one) on 127.0.0.1 until Ctrl-C."""
    from compiler.document import EditError
    from pelea_py.app.preflight import PreflightError, model_path
    from pelea_py.editor.live import LiveError
    from pelea_py.editor.serve import serve

    try:
        model = model_path(args.model) if args.model else None
        runs_root = Path(args.runs_dir) if args.runs_dir else None
        if args.namespace and not args.attach:
            return _fail("pelea edit: --namespace goes with --attach (the session to follow)")
        return serve(model, args.port, open_browser=not args.no_browser, attach=args.attach, runs_root=runs_root,
                     namespace=args.namespace or "")
    except KeyboardInterrupt:  # Ctrl-C is how the editor stops (uvicorn re-raises it once it has shut down)
        return 0
    except (EditError, PreflightError, ModelError, LiveError) as error:
        return _fail(str(error))
    except OSError as error:
        return _fail(f"cannot serve the editor on port {args.port}: {error.strerror}")


def _draw(args: argparse.Namespace) -> int:
    """The model's diagram as an SVG or PNG file, without a browser."""
    from pelea_py.app.preflight import PreflightError, model_path
    from pelea_py.report.drawing import DrawError, draw_file

    try:
        written = draw_file(model_path(args.model), Path(args.output), args.panel)
    except (DrawError, PreflightError, ModelError) as error:
        return _fail(str(error))
    except OSError as error:
        return _fail(f"{args.output}: cannot write the picture: {error.strerror}")
    print(f"{args.model} -> {written}")
    return 0


def _report(args: argparse.Namespace) -> int:
    """A finished (or running) session as a self-contained page or a timeline picture."""
    from pelea_py.core.files import write_atomically
    from pelea_py.report.page import report_html
    from pelea_py.report.story import read_trace, tell, timeline_svg

    run_dir, output = Path(args.run_dir), Path(args.output)
    if output.suffix.lower() not in (".html", ".svg"):
        return _fail(f"{output}: report writes .html (the whole session) or .svg (its timeline)")
    try:
        story = tell(read_trace(run_dir / "trace.jsonl"))
    except (FileNotFoundError, OSError) as error:
        return _fail(f"pelea report: {error}")
    if story.start is None:
        return _fail(f"pelea report: {run_dir / 'trace.jsonl'} has no message of the run's session")
    text = report_html(run_dir, story) if output.suffix.lower() == ".html" else timeline_svg(story)
    try:
        output.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(output, text)
    except OSError as error:
        return _fail(f"{output}: cannot write the report: {error.strerror}")
    outcome = story.outcome[1] if story.outcome else "no outcome"
    print(f"{run_dir}: {len(story.spans)} steps, {len(story.events)} event(s), {len(story.replans)} replan(s), "
          f"{outcome} -> {output}")
    return 0


SERVE_HELP = """Each session of the day file runs as its own pelea run, all at once, each in the namespace
named by its name and on a ROS domain of its own (consecutive from ROS_DOMAIN_ID, if set); one that
fails leaves the others running. Exit 0 when every session reached its goal. The day file:

  sessions:
    - name: room1
      model: rehabilitation                        # a shipped scenario, or a model .xml
      inject_after: [[correct-pose, patient-left p1]]
    - name: room2
      model: my-use-case/model.xml                 # relative to the day file
      problem: morning
      set: [sim_robot.command_duration=0.3]
"""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pelea", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    compile_cmd = commands.add_parser("compile", help="compile a use-case model (XML) into PDDL")
    compile_cmd.add_argument("model", help="the use-case model file (.xml) or a shipped scenario's name")
    compile_cmd.add_argument("-o", "--output", required=True, help="output folder")
    compile_cmd.add_argument("--target", choices=TARGETS, default="numeric", help="PDDL flavour (default: numeric)")
    compile_cmd.add_argument("--problem", help="compile only this problem of the model")
    compile_cmd.add_argument("--catalogue", metavar="DIR", help="also check the catalogues in this folder")
    compile_cmd.set_defaults(handler=_compile)

    check = commands.add_parser("check", help="every check pelea run makes, without writing or starting anything")
    check.add_argument("model", nargs="?", help="the use-case model file (.xml) or a shipped scenario's name")
    check.add_argument("--domain", metavar="D.pddl", help="check a PDDL pair instead (with --problem P.pddl)")
    check.add_argument("--catalogue", metavar="DIR", help="the folder with high_to_low.yaml / low_to_high.yaml "
                       "(default: the model's folder)")
    check.add_argument("--target", choices=TARGETS, help="check one target only (default: both)")
    check.add_argument("--robot", metavar="FILE", help="also check a robot catalogue (the ros driver's; docs/robots.md)")
    check.add_argument("--problem", help="check only this problem of the model (with --domain: the PDDL problem file)")
    check.set_defaults(handler=_check)

    run = commands.add_parser("run", help="run a scenario (or a PDDL pair) on the simulated robot")
    run.add_argument("scenario", nargs="?", help="a shipped scenario name or a model .xml")
    run.add_argument("--domain", help="a PDDL domain file (with --problem FILE)")
    run.add_argument("--problem", help="with a model: the problem to run (by name); with --domain: the PDDL problem file")
    run.add_argument("--catalogue", metavar="DIR", help="the folder with high_to_low.yaml / low_to_high.yaml "
                     "(default: the model's folder, else identity)")
    run.add_argument("--target", choices=TARGETS, default="numeric", help="compile a scenario for this target")
    run.add_argument("--robot", metavar="FILE", help="drive a ROS 2 robot (action servers, topics) as this robot "
                     "catalogue says, instead of the simulated one (docs/robots.md)")
    run.add_argument("--timeout", type=_seconds, default=300.0, help="give up after this many seconds")
    run.add_argument("--max-restarts", type=_count, default=3, metavar="N",
                     help="restart a node that dies mid-session up to N times (default 3; 0: a death ends the run)")
    run.add_argument("--inject-after", nargs=2, action="append", metavar=("ACTION", "EVENT"),
                     help='inject EVENT (e.g. "patient-left p1") right after ACTION is dispatched; ACTION may give '
                          'the arguments and the occurrence: "correct-pose nao e1 p1#2" (README)')
    run.add_argument("--set", action="append", metavar="NODE.PARAM=VALUE", help="override a node parameter")
    run.add_argument("--side", choices=SIDES, help="start one side only, the robot on its own host: 'robot' on the "
                     "robot's computer, 'server' on the server (with --peer, --key, --session; README)")
    run.add_argument("--peer", metavar="ADDRESS", help="with --side: the other host's IP address")
    run.add_argument("--key", metavar="FILE", help="with --side: the pair's key file (pelea pair), copied to both hosts")
    run.add_argument("--session", metavar="ID", help="with --side: the session id, the same on both hosts, new each time")
    run.set_defaults(handler=_run)

    serve = commands.add_parser("serve", help="run a day of sessions at once, each in its own namespace (a room each)",
                                description=SERVE_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    serve.add_argument("day", help="the day file (.yaml): sessions, each with name and model")
    serve.add_argument("--timeout", type=_seconds, default=600.0, help="each session gives up after this many seconds")
    serve.add_argument("--runs-dir", help="where run folders go (default ./runs or $PELEA_RUNS_DIR)")
    serve.set_defaults(handler=_serve)

    pair = commands.add_parser("pair", help="make the key file the two hosts of a split run share (pelea run --side)")
    pair.add_argument("key", help="the key file to create (owner-only); copy it to the other host")
    pair.set_defaults(handler=_pair)

    for sub in (run,):
        sub.add_argument("--runs-dir", help="where run folders go (default ./runs or $PELEA_RUNS_DIR)")
        sub.add_argument("--namespace", type=_namespace, metavar="NAME",
                         help="every node and topic of the session under /NAME: sessions in different namespaces "
                              "on one ROS domain never hear each other")

    inject = commands.add_parser("inject", help="publish an exogenous event to the running system")
    inject.add_argument("event")
    inject.add_argument("args", nargs="*")
    inject.set_defaults(handler=_inject)

    status = commands.add_parser("status", help="show the running session's status")
    status.add_argument("--timeout", type=_seconds, default=5.0)
    status.set_defaults(handler=_status)

    echo = commands.add_parser("echo", help="print the messages on a topic of the running system")
    echo.add_argument("topic")
    echo.add_argument("--count", type=_count, default=0, help="stop after N messages (default: until Ctrl-C)")
    echo.add_argument("--timeout", type=_seconds, default=3600.0)
    echo.set_defaults(handler=_echo)

    edit = commands.add_parser("edit", help="draw and check a use case in the browser (served on 127.0.0.1)")
    edit.add_argument("model", nargs="?", help="the model .xml (or a shipped scenario's name); none: a new use case")
    edit.add_argument("--port", type=_port, default=0, help="the port to serve on (default: a free one)")
    edit.add_argument("--no-browser", action="store_true", help="only print the URL; do not open a browser")
    edit.add_argument("--attach", action="store_true",
                      help="follow the session running in the runs folder (and edit its model if none is given)")
    edit.add_argument("--runs-dir", help="where sessions run from the editor go (default ./runs or $PELEA_RUNS_DIR)")
    edit.add_argument("--namespace", type=_namespace, metavar="NAME", help="with --attach: the session run with this --namespace")
    edit.set_defaults(handler=_edit)

    draw = commands.add_parser("draw", help="draw a model's diagram into an .svg or .png file")
    draw.add_argument("model", help="the model .xml or a shipped scenario's name")
    draw.add_argument("-o", "--output", required=True, help="the picture file (.svg or .png)")
    draw.add_argument("--panel", metavar="NAME", help="only one panel: flow (the nominal flow) or an event's name")
    draw.set_defaults(handler=_draw)

    report = commands.add_parser("report", help="a run folder's session as a self-contained .html page or an .svg timeline")
    report.add_argument("run_dir", help="the run folder (runs/<run>/, with its trace.jsonl)")
    report.add_argument("-o", "--output", required=True, help="the report file (.html or .svg)")
    report.set_defaults(handler=_report)

    for sub in (inject, status, echo):
        sub.add_argument("--runs-dir", help="where the running session's folder is (default ./runs)")
        sub.add_argument("--namespace", type=_namespace, metavar="NAME", help="the session run with this --namespace")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except UsageError as error:
        return _fail(f"pelea {args.command}: {error}")
    except BrokenPipeError:  # `pelea echo ... | head`: the reader has what it wanted; not an error to show
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # the exit's flush must not fail again
        return 0


if __name__ == "__main__":
    sys.exit(main())
