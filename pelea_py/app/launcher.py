"""Starting a topology's nodes as separate processes, and stopping every one of them.

There is no ``ros2 launch`` on PyPI, so this is ours: it prepares a run folder
(compiled PDDL, parameters file, logs, the nodes' memory), starts each node with
the localhost-only environment, restarts a node that dies mid-session (it comes
back from its memory and the latched topics), and on exit stops every child it
started — SIGTERM, a short wait, then SIGKILL — so no process is ever left behind.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from compiler.errors import did_you_mean
from compiler.inputs import InputError, read_regular
from compiler.output import write_outputs
from pelea_py.app.preflight import Catalogues, CheckedModel, check_scenario, object_types
from pelea_py.app.runs import current_run_file, prune_runs
from pelea_py.app.sides import Split
from pelea_py.app.topology import STANDARD, Topology
from pelea_py.core.catalogue import CatalogueError, check_catalogues
from pelea_py.core.files import write_atomically
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.errors import PeleaError
from pelea_py.ros.node import ros_environment
from pelea_py.ros.processes import LAUNCHER_PID_VARIABLE, become_subreaper, children_of, stop_children
from pelea_py.ros.seal import SECRET_NAME, make_secret
from pelea_py.ros.shared_memory import clean_domain, clean_stale
from sim_robot.script import ACTION_SCRIPTS

if TYPE_CHECKING:
    from pelea_py.core.task import Task

class LaunchError(PeleaError):
    """A run that cannot start: unknown scenario, bad PDDL, a node that dies at once."""


@dataclass
class RunConfig:
    """Everything the nodes need, gathered in the run folder."""

    name: str
    run_dir: Path
    domain: Path
    problem: Path
    usecase: Path | None = None
    high_to_low: Path | None = None
    low_to_high: Path | None = None
    settings: dict[str, dict] = field(default_factory=dict)
    objects: dict[str, list[str]] = field(default_factory=dict)  # each object's types, for pelea inject
    model: Path | None = None  # the use-case model it was compiled from, for pelea edit --attach
    topology: Topology = STANDARD  # the nodes to start
    namespace: str = ""  # every node and topic of the session under it ("/room1"); "" for none
    split: Split | None = None  # this host runs one side only (the robot on its own host); None for both

    def nodes_here(self) -> list[str]:
        """The nodes this host starts: the whole topology, or one side of a split run."""
        return (self.topology.side(self.split.side) if self.split else self.topology).names()

    def use_split(self, split: Split, key: bytes, runs_root: Path) -> None:
        """Make this a split run's side: its session id, the pair's key as the run's secret."""
        split.claim_session(runs_root)
        self.secret_file.unlink(missing_ok=True)
        make_secret(self.run_dir, key)
        self.split = split

    @property
    def memory_dir(self) -> Path:
        """Where the stateful nodes keep what a restart must find (see :mod:`pelea_py.memory`)."""
        return self.run_dir / "memory"

    @property
    def secret_file(self) -> Path:
        """The run's secret (owner-only): every process of the run seals and checks messages with it."""
        return self.run_dir / SECRET_NAME

    @property
    def session(self) -> str:
        """The run's session id: every node takes only messages that carry it."""
        return self.split.session if self.split else self.run_dir.name

    def parameters(self) -> dict:
        common = {"domain": str(self.domain), "problem": str(self.problem), "session": self.session,
                  "secret_file": str(self.secret_file), "memory_dir": str(self.memory_dir)}
        if self.usecase:
            common["usecase"] = str(self.usecase)
        if self.split:  # the nodes' clocks stop while the other host is silent
            common["link_other_side"] = self.split.other_side
        per_node = {name: dict(values) for name, values in self.settings.items()}
        if self.high_to_low:
            per_node.setdefault("high_to_low", {})["catalogue"] = str(self.high_to_low)
        if self.low_to_high:
            per_node.setdefault("low_to_high", {})["catalogue"] = str(self.low_to_high)
            per_node.setdefault("sim_robot", {})["catalogue"] = str(self.low_to_high)
        monitoring = per_node.setdefault("monitoring", {})
        others = (n for n in self.topology.names() if n != "monitoring")
        monitoring.setdefault("wait_for_nodes", ",".join([*others, "pelea_observer"]))
        monitoring.setdefault("start_file", str(self.run_dir / "trace-ready"))
        document = {"/**": {"ros__parameters": common}}
        for name, values in per_node.items():
            document[f"{self.namespace}/{name}"] = {"ros__parameters": values}  # the node's full name
        return document


def new_run_dir(runs_root: Path, name: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    run_dir = runs_root / f"{stamp}-{name[:60]}-{os.getpid()}"  # a long use-case name still makes a folder name
    try:
        runs_root.mkdir(parents=True, exist_ok=True)
        run_dir.mkdir(mode=0o700)  # ours only, and new: a folder someone prepared is never taken (FileExistsError)
        (run_dir / "logs").mkdir()
        make_secret(run_dir)
    except OSError as error:
        raise LaunchError(f"{runs_root}: cannot make a run folder there ({error.strerror})") from None
    prune_runs(runs_root, spare=run_dir)
    return run_dir


def model_config(scenario: str, runs_root: Path, target: str = "numeric", problem: str | None = None,
                 catalogue_dir: Path | None = None, overrides: dict[str, Path] | None = None) -> RunConfig:
    """Check a scenario or model file with its catalogues, then prepare its run folder."""
    return scenario_config(check_scenario(scenario, target, problem, catalogue_dir, overrides), runs_root)


def check_robot_script(settings: dict[str, dict], info: UseCaseInfo) -> None:
    """The actions ``sim_robot.fail_once`` / ``delay_once`` name are the robot's: a misspelt one (or
    the architecture's bookkeeping, which never fails) would let a failure test pass without it."""
    actions = sorted(info.actions)
    for parameter, read in ACTION_SCRIPTS.items():
        try:
            script = read(settings.get("sim_robot", {}).get(parameter, ""))
        except ValueError as error:
            raise LaunchError(f"--set sim_robot.{parameter}: {error}") from None
        for name in script:
            if name in info.bookkeeping:
                raise LaunchError(f"--set sim_robot.{parameter}: '{name}' is the architecture's bookkeeping, which "
                                  f"the robot never performs, so it never fails nor waits")
            if name not in info.actions:
                raise LaunchError(f"--set sim_robot.{parameter}: '{name}' is not an action of the robot"
                                  f"{did_you_mean(name, actions)} (actions: {', '.join(actions)})")


#: The model's copy in a run folder's ``compiled/``.
MODEL_COPY = "model.xml"


def scenario_config(checked: CheckedModel, runs_root: Path, settings: dict[str, dict] | None = None) -> RunConfig:
    """A checked model's files (compiled PDDL, use case, catalogues) in a fresh run folder, with the
    nodes' ``settings`` (checked first: nothing is made for a run that cannot be)."""
    check_robot_script(settings or {}, checked.info)
    name = checked.compiled.model.name
    run_dir = new_run_dir(runs_root, name)
    out = run_dir / "compiled"
    write_outputs(out, checked.compiled.files)
    # the model as it was run, beside its PDDL: the report draws its flow and tells its recoveries from it
    (out / MODEL_COPY).write_bytes(Path(checked.compiled.model.file).read_bytes())
    (problem,) = checked.compiled.problem_files()
    catalogues = checked.catalogues
    return RunConfig(
        name=name,
        run_dir=run_dir,
        domain=out / "domain.pddl",
        problem=out / problem,
        usecase=out / "usecase.yaml",
        high_to_low=catalogues.high_to_low or out / "high_to_low.yaml",
        low_to_high=catalogues.low_to_high or out / "low_to_high.yaml",
        objects=object_types(checked.compiled.model, checked.problem),
        model=Path(checked.compiled.model.file).resolve(),
        settings=settings or {},
    )


def check_pddl_pair(domain: Path, problem: Path, catalogues: Catalogues = Catalogues(),
                    settings: dict[str, dict] | None = None) -> tuple[Task, UseCaseInfo]:
    """Every check of a PDDL pair before anything starts: both files read, the task loaded as every
    node will load it, the catalogues and the robot's script checked against it."""
    from pelea_py.core.pddl_input import load_task, pddl_domain_name  # unified-planning: only for a PDDL pair, to check it

    for path, what in ((domain, "PDDL domain"), (problem, "PDDL problem")):
        try:
            read_regular(path, what)
        except InputError as error:
            raise LaunchError(str(error)) from None
    task = load_task(domain, problem)
    info = UseCaseInfo.of_task(pddl_domain_name(domain), task)
    try:
        check_catalogues(info, catalogues.high_to_low, catalogues.low_to_high)
    except CatalogueError as error:
        raise LaunchError(str(error)) from None
    check_robot_script(settings or {}, info)
    return task, info


def pddl_config(domain: Path, problem: Path, runs_root: Path, catalogues: Catalogues = Catalogues(),
                settings: dict[str, dict] | None = None) -> RunConfig:
    """Any domain/problem pair: loaded and its catalogues checked before any node starts.

    The run folder gets a ``usecase.yaml`` of the pair (every predicate sensed, no
    events), so every node reads the same kind of use case whatever its source.
    """
    task, info = check_pddl_pair(domain, problem, catalogues, settings)
    run_dir = new_run_dir(runs_root, Path(problem).stem)
    usecase = run_dir / "usecase.yaml"
    usecase.write_text(info.manifest(), encoding="utf-8")
    return RunConfig(name=Path(problem).stem, run_dir=run_dir, domain=Path(domain).resolve(),
                     problem=Path(problem).resolve(), usecase=usecase,
                     high_to_low=catalogues.high_to_low, low_to_high=catalogues.low_to_high,
                     objects=task.object_types(), settings=settings or {})


def choose_domain_id(agreed: int | None = None) -> int:
    """The caller's ROS_DOMAIN_ID if it set one, else ``agreed`` (a split run's, the same on both
    hosts), else a private one for this run."""
    given = os.environ.get("ROS_DOMAIN_ID")
    if given and given.isdigit():
        return int(given)
    return agreed if agreed is not None else 1 + os.getpid() % 100


#: Exit code of a node that could not start (bad parameters, unreadable files): restarting
#: it would fail the same way.
CANNOT_START = 2


class Launcher:
    """Owns the node processes of one run."""

    def __init__(self, config: RunConfig, domain_id: int, max_restarts: int = 3) -> None:
        self.config = config
        self.max_restarts = max_restarts
        self.restarts: dict[str, int] = {}
        self.domain_id = domain_id
        self.env = ros_environment(domain_id, log_dir=config.run_dir / "ros-log",
                                   peer=config.split.peer if config.split else "")
        # A planner killed mid-call leaves its temporary folder behind: keep them in the run folder.
        self.tmp = config.run_dir / "tmp"
        self.env["TMPDIR"] = str(self.tmp)
        self.env[LAUNCHER_PID_VARIABLE] = str(os.getpid())  # a node whose launcher is gone stops (ExitGuard)
        self.strangers = frozenset(children_of(os.getpid()))  # children this process had before the run
        self.params_file = config.run_dir / "params.yaml"
        self.processes: dict[str, subprocess.Popen] = {}
        self.logs: list = []
        self.reaper: subprocess.Popen | None = None
        self.current_run: Path | None = None

    def start(self, runs_root: Path | None = None) -> None:
        self.tmp.mkdir(exist_ok=True)
        clean_stale()  # shared memory a killed run could not remove
        clean_domain(self.domain_id)  # ports of this domain no participant reads from any more
        become_subreaper()
        self.params_file.write_text(yaml.safe_dump(self.config.parameters(), sort_keys=False))
        self.start_reaper(runs_root or self.config.run_dir.parent)
        for name in self.config.nodes_here():
            self.start_node(name)
        self.tell_reaper()

    def start_reaper(self, runs_root: Path) -> None:
        """The process that ends the run if this one is killed (:mod:`pelea_py.app.reaper`)."""
        log = open(self.config.run_dir / "logs" / "reaper.log", "ab")
        self.logs.append(log)
        command = [sys.executable, "-m", "pelea_py.app.reaper", str(self.config.run_dir),
                   str(current_run_file(runs_root, self.config.namespace)), str(self.domain_id)]
        self.reaper = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=log, stderr=subprocess.STDOUT,
                                       start_new_session=True, text=True)

    def tell_reaper(self, last: bool = False) -> None:
        """The nodes' process ids (or, ``last``, that the run ended normally) to the reaper."""
        if self.reaper is None or self.reaper.stdin is None:
            return
        line = "done" if last else " ".join(str(p.pid) for p in self.processes.values() if p.poll() is None)
        with contextlib.suppress(OSError, ValueError):  # a reaper gone: nothing to tell
            self.reaper.stdin.write(line + "\n")
            self.reaper.stdin.flush()

    def start_node(self, name: str) -> None:
        log = open(self.config.run_dir / "logs" / f"{name}.log", "ab")
        self.logs.append(log)
        command = [sys.executable, "-m", self.config.topology.module(name), "--ros-args", "--params-file", str(self.params_file)]
        if self.config.namespace:  # its topics are relative: the whole session moves under the namespace
            command += ["-r", f"__ns:={self.config.namespace}"]
        self.processes[name] = subprocess.Popen(
            command, env=self.env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            start_new_session=True, preexec_fn=die_with_parent,
        )

    def stop_node(self, name: str) -> None:
        """SIGTERM (and SIGCONT, should it be stopped) to one node: it ends, and is restarted as a dead one."""
        for sig in (signal.SIGTERM, signal.SIGCONT):
            _signal_group(self.processes[name], sig)

    def dead_nodes(self) -> dict[str, int]:
        return {n: p.returncode for n, p in self.processes.items() if p.poll() is not None}

    def may_restart(self, name: str, code: int) -> bool:
        return code != CANNOT_START and self.restarts.get(name, 0) < self.max_restarts

    def why_not_restarted(self, name: str, code: int) -> str:
        """Why a dead node is not started again, for the run's last line."""
        if code == CANNOT_START:
            return ": it could not start, and would fail the same way again"
        return f", and was restarted {self.restarts.get(name, 0)} time(s) already (--max-restarts {self.max_restarts})"

    def restart_node(self, name: str) -> int:
        """Start a dead node again; returns how many times it has been restarted."""
        self.restarts[name] = self.restarts.get(name, 0) + 1
        self.start_node(name)
        self.tell_reaper()
        return self.restarts[name]

    def log_tail(self, name: str, lines: int = 5) -> str:
        text = (self.config.run_dir / "logs" / f"{name}.log").read_text(errors="replace").strip().splitlines()
        return "\n".join(text[-lines:])

    def stop(self, grace: float = 1.0) -> None:
        """SIGTERM every child, wait ``grace`` seconds, SIGKILL what is left; reap all.

        A node exits on SIGTERM in well under a second; one that does not — decision support in the middle of a planner call — is
        killed, so that Ctrl-C takes under 2 s every time."""
        for process in self.processes.values():
            if process.poll() is None:
                _signal_group(process, signal.SIGTERM)
        deadline = time.monotonic() + grace
        for process in self.processes.values():
            remaining = max(0.0, deadline - time.monotonic())
            try:
                process.wait(timeout=remaining)
            except subprocess.TimeoutExpired:
                _signal_group(process, signal.SIGKILL)
                process.wait(timeout=5)
        self.stop_reaper()
        stop_children(grace, keep=self.strangers)  # planners handed over by a node that died mid-call
        clean_stale(min_age=1.0)  # a node that had to be killed could not remove its shared memory
        clean_domain(self.domain_id, min_age=0.0)  # every participant of the run is gone
        for log in self.logs:
            log.close()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def stop_reaper(self) -> None:
        """The run ended here, normally: the reaper has nothing to do."""
        if self.reaper is None:
            return
        self.tell_reaper(last=True)
        with contextlib.suppress(OSError, ValueError):
            if self.reaper.stdin is not None:
                self.reaper.stdin.close()
        try:
            self.reaper.wait(timeout=2)
        except subprocess.TimeoutExpired:
            self.reaper.kill()
            self.reaper.wait(timeout=2)
        self.reaper = None

    def write_current_run(self, runs_root: Path, objects: dict[str, list[str]]) -> Path:
        """What ``pelea inject`` and ``pelea status`` need to find this run."""
        self.current_run = current_run_file(runs_root, self.config.namespace)
        self._current_info = {
            "pid": os.getpid(),
            "domain_id": self.domain_id,
            "session": self.config.session,
            "run_dir": str(self.config.run_dir),
            "usecase": str(self.config.usecase) if self.config.usecase else None,
            "objects": objects,  # each object's type and the types above it, for pelea inject
            "model": str(self.config.model) if self.config.model else None,  # for pelea edit --attach
            "namespace": self.config.namespace,
            "peer": self.config.split.peer if self.config.split else "",  # a split run's other host
        }
        return self.update_current_run()

    def update_current_run(self) -> Path:
        """Rewrite ``current-run.json`` with the nodes' present pids (after a restart)."""
        info = {**self._current_info, "nodes": {name: process.pid for name, process in self.processes.items()},
                "restarts": dict(self.restarts)}
        assert self.current_run is not None, "write_current_run first"
        write_atomically(self.current_run, json.dumps(info, indent=2))
        return self.current_run


def die_with_parent() -> None:
    """Linux: a node gets SIGTERM if the launcher dies, even by SIGKILL, so none is left behind."""
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


PR_SET_PDEATHSIG = 1


def _signal_group(process: subprocess.Popen, sig: int) -> None:
    try:
        os.killpg(process.pid, sig)  # the node and anything it started (a planner run)
    except ProcessLookupError:
        pass
