"""A day of sessions on one server: ``pelea serve DAY.yaml`` runs each listed session at once.

A care home has a robot per room: each session of the day file runs as its own
``pelea run`` in a namespace of its own (the room) and on a ROS domain of its own (so
that DDS discovery, and every participant's ports to every other, stay within a
session), from one runs folder, started together and followed until each has its outcome. Each keeps
its own nodes, memory, secret, trace and exit code, in its own process group: one
that fails, is refused or is stopped leaves the others running. The console gets one
line per session when it starts and when it ends, then the day's table; the exit code
is 0 only if every session reached its goal.

The day file::

    sessions:
      - name: room1                  # the session's namespace, unique in the day
        model: rehabilitation        # a shipped scenario or a model .xml (relative to the day file)
        problem: morning             # optional, as pelea run --problem
        target: classical            # optional (default numeric)
        inject_after: [[correct-pose, patient-left p1]]   # optional, as --inject-after
        set: [sim_robot.command_duration=0.3]             # optional, as --set
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from pelea_py.app.runs import as_namespace
from pelea_py.core.located_yaml import LocatedYaml
from pelea_py.errors import PeleaError

SESSION_KEYS = ("name", "model", "problem", "target", "inject_after", "set")


class DayError(PeleaError):
    """A day file that cannot be run as written (one line, naming the file, the line and the key)."""


@dataclass(frozen=True)
class PlannedSession:
    name: str
    model: str
    problem: str = ""
    target: str = ""
    inject_after: tuple[tuple[str, str], ...] = ()
    settings: tuple[str, ...] = ()

    def arguments(self) -> list[str]:
        """The ``pelea run`` arguments of this session."""
        args = [self.model, "--namespace", self.name]
        if self.problem:
            args += ["--problem", self.problem]
        if self.target:
            args += ["--target", self.target]
        for after, event in self.inject_after:
            args += ["--inject-after", after, event]
        for setting in self.settings:
            args += ["--set", setting]
        return args


def read_day(path: Path) -> list[PlannedSession]:
    """The sessions of a day file, each checked for what can be known before anything starts."""
    doc = LocatedYaml(path, DayError, "the day file")
    data = doc.data if isinstance(doc.data, dict) else None
    if data is None or set(data) != {"sessions"} or not isinstance(data["sessions"], list) or not data["sessions"]:
        raise doc.error((), "a day file is a mapping with one key, sessions: a list of sessions (see pelea serve --help)")
    planned, names = [], set()
    for number, entry in enumerate(data["sessions"]):
        session = _session(doc, number, entry, path.parent)
        if session.name in names:
            raise doc.error(("sessions", number, "name"), f"name '{session.name}' is given to two sessions: "
                                                          "each session runs in a namespace of its own")
        names.add(session.name)
        planned.append(session)
    return planned


def _session(doc: LocatedYaml, number: int, entry: object, folder: Path) -> PlannedSession:
    where = ("sessions", number)
    if not isinstance(entry, dict):
        raise doc.error(where, "each session is a mapping with name and model (and problem, target, inject_after, set)")
    for key in entry:
        if key not in SESSION_KEYS:
            raise doc.error((*where, key), f"unknown key '{key}' (keys: {', '.join(SESSION_KEYS)})")
    for key in ("name", "model"):
        if not isinstance(entry.get(key), str) or not entry[key]:
            raise doc.error((*where, key) if key in entry else where, f"a session needs a {key} (text)")
    name = entry["name"]
    if "/" in name or as_namespace(name) is None:  # one level: the room
        raise doc.error((*where, "name"), f"name '{name}' is not a namespace: letters, digits and _, "
                                          "starting with a letter")
    model = entry["model"]
    if model.endswith(".xml") and not Path(model).is_absolute():
        model = str(folder / model)
    injections = entry.get("inject_after") or []
    if not isinstance(injections, list) or not all(isinstance(i, list) and len(i) == 2 and all(isinstance(x, str)
                                                                                               for x in i)
                                                  for i in injections):
        raise doc.error((*where, "inject_after"), "inject_after is a list of [ACTION, EVENT] pairs of text")
    settings = entry.get("set") or []
    if not isinstance(settings, list) or not all(isinstance(x, str) for x in settings):
        raise doc.error((*where, "set"), "set is a list of NODE.PARAM=VALUE texts")
    return PlannedSession(name, model, str(entry.get("problem") or ""), str(entry.get("target") or ""),
                          tuple((a, e) for a, e in injections), tuple(settings))


@dataclass
class Running:
    planned: PlannedSession
    process: subprocess.Popen
    output: Path
    started: float
    code: int | None = None
    ended: float = 0.0
    last_line: str = field(default="")


def serve(day: list[PlannedSession], runs_root: Path, timeout: float, echo: Callable[[str], None] = print,
          domain_id: int | None = None) -> int:
    """Run the day's sessions at once; 0 when every one reached its goal."""
    folder = runs_root / f"day-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}"
    folder.mkdir(parents=True)
    env = dict(os.environ, PELEA_RUNS_DIR=str(runs_root))
    first = domain_id if domain_id is not None else _first_domain(len(day))
    interrupted: list[int] = []
    previous = {s: signal.signal(s, lambda number, _: interrupted.append(number)) for s in (signal.SIGINT, signal.SIGTERM)}
    running: list[Running] = []
    try:
        for number, planned in enumerate(day):  # a domain each: DDS discovery stays within a session
            running.append(_start(planned, folder, {**env, "ROS_DOMAIN_ID": str(first + number)}, timeout))
            echo(f"{planned.name}: started ({' '.join(planned.arguments())})")
        _follow(running, echo, interrupted)
    finally:
        for session in running:
            _stop(session)
        for number, handler in previous.items():
            signal.signal(number, handler)
    _table(running, echo, folder)
    return 0 if all(s.code == 0 for s in running) else 1


def _first_domain(count: int) -> int:
    """The first of ``count`` consecutive ROS domains for the day: the caller's ROS_DOMAIN_ID, else one
    from this process's id, all within the domains a machine's ports allow (0..232)."""
    given = os.environ.get("ROS_DOMAIN_ID", "")
    start = int(given) if given.isdigit() else 1 + os.getpid() % 100
    return start if start + count - 1 <= 232 else max(0, 232 - count + 1)


def _start(planned: PlannedSession, folder: Path, env: dict[str, str], timeout: float) -> Running:
    output = folder / f"{planned.name}.out"
    with open(output, "wb") as out:
        process = subprocess.Popen([sys.executable, "-m", "pelea_py.cli", "run", *planned.arguments(),
                                    "--timeout", f"{timeout:g}"], env=env, stdout=out, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, start_new_session=True)
    return Running(planned, process, output, time.monotonic())


def _follow(running: list[Running], echo: Callable[[str], None], interrupted: list[int]) -> None:
    forwarded = False
    while any(s.code is None for s in running):
        if interrupted and not forwarded:  # Ctrl-C: every session stops the way pelea run stops on it
            forwarded = True
            echo("interrupted: stopping every session")
            for session in running:
                _signal(session, signal.SIGINT)
        for session in running:
            if session.code is None and session.process.poll() is not None:
                session.code, session.ended = session.process.returncode, time.monotonic()
                session.last_line = _outcome_line(session.output)
                echo(f"{session.planned.name}: {session.last_line} (exit {session.code}, "
                     f"{session.ended - session.started:.1f} s)")
        time.sleep(0.1)


def _outcome_line(output: Path) -> str:
    """What the session's pelea run said last about its outcome (its GOAL REACHED, FINISHED or FAILED line)."""
    lines = output.read_text(errors="replace").splitlines()
    said = [line for line in lines if "GOAL REACHED" in line or "FINISHED" in line or line.startswith(("FAILED", "pelea"))
            or "interrupted" in line]
    line = (said[-1] if said else (lines[-1] if lines else "no output")).strip()
    return re.sub(r"^\[\s*[\d.]+s\]\s*", "", line)[:300]  # without the session's own clock


def _signal(session: Running, sig: int) -> None:
    try:
        os.killpg(session.process.pid, sig)
    except ProcessLookupError:
        pass


def _stop(session: Running, grace: float = 10.0) -> None:
    """A session still running when serve ends (an exception, a second Ctrl-C): stopped, never left behind."""
    if session.process.poll() is not None:
        return
    _signal(session, signal.SIGINT)
    try:
        session.process.wait(grace)
    except subprocess.TimeoutExpired:
        _signal(session, signal.SIGKILL)
        session.process.wait(grace)


def _table(running: list[Running], echo: Callable[[str], None], folder: Path) -> None:
    reached = sum(s.code == 0 for s in running)
    echo(f"day: {reached} of {len(running)} session(s) reached their goal; each one's output in {folder}")
    width = max(len(s.planned.name) for s in running)
    for session in running:
        seconds = (session.ended or time.monotonic()) - session.started
        echo(f"  {session.planned.name:<{width}}  exit {session.code}  {seconds:6.1f} s  {session.last_line}")
