"""Every ``pelea`` command of the README's code blocks, run as written, in a folder of its own.

The commands are read from README.md itself, so an example added or changed there is run
here. The folder looks like the repository's root to them: ``.venv`` and ``scenarios`` link to
the real ones. The README's placeholders are made real, not rewritten: ``D.pddl`` and
``P.pddl`` are a small PDDL pair, ``path/to/my-use-case/`` is a use case of one's own with its
catalogues beside it (tests/own_use_case), and ``runs/<run>`` — the only text substituted — is
a run folder an earlier command of this module made.

``make`` lines are not run: each first makes ``.venv`` (pip); ``make demo`` is then the README's
``pelea run rehabilitation --inject-after correct-pose "patient-left p1"`` (run here) with slower
robot commands, ``make test`` is this whole suite (11 minutes), ``make bench`` and ``make soak``
are benchmarks and long runs (many minutes each).

Lines with a host's prompt (``robot$``, ``server$``: the two hosts of a split run) are not run here:
``tests/test_two_hosts.py`` runs those commands on two network namespaces of its own.

A block's ``.venv/bin/python -m skill_robot … &`` lines are the robot its ``pelea run --robot`` drives:
started first (without the ``&``), in the same folder and domain, and stopped after the session.

``pelea edit`` serves until Ctrl-C: it is checked to print its URL and serve the page, then
stopped with SIGINT (the browser it opens is ``BROWSER=true``: none). The commands "from a
second terminal, while a session runs" run beside the first ``pelea run`` of their block.
Every process runs with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and a private
``ROS_DOMAIN_ID``, in its own process group, stopped (its group only) if a check fails.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from pelea_py.cli import _settings
from pelea_py.ros.parameters import SettingError
from tests.system import alive, private_domain_id

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PELEA = (".venv/bin/pelea", "pelea")
SECOND_TERMINAL = {"inject", "status", "echo"}  # talk to a running session
RUN_PLACEHOLDER = "runs/<run>"

CORRIDOR = ROOT / "tests" / "fixtures" / "corridor"  # the README's D.pddl and P.pddl: a tiny pair


def readme_blocks() -> list[list[list[str]]]:
    """Each fenced block's commands (argument lists), comments and non-pelea lines left out."""
    text = README.read_text(encoding="utf-8")
    blocks = []
    for body in re.findall(r"^```[^\n]*\n(.*?)^```", text, re.DOTALL | re.MULTILINE):
        commands = [shlex.split(line, comments=True) for line in body.splitlines()]
        commands = [c for c in commands if c and c[0] in PELEA]
        if commands:
            blocks.append(commands)
    return blocks


def readme_make_lines() -> list[str]:
    text = README.read_text(encoding="utf-8")
    return [line.split("#")[0].strip() for body in re.findall(r"^```[^\n]*\n(.*?)^```", text, re.DOTALL | re.MULTILINE)
            for line in body.splitlines() if line.startswith("make ")]


SKILL_ROBOT = (".venv/bin/python", "-m", "skill_robot")


def readme_robots() -> dict[str, list[list[str]]]:
    """For each ``pelea run`` (by its text) of a block with ``python -m skill_robot … &`` lines: those robots."""
    text = README.read_text(encoding="utf-8")
    found: dict[str, list[list[str]]] = {}
    for body in re.findall(r"^```[^\n]*\n(.*?)^```", text, re.DOTALL | re.MULTILINE):
        commands = [shlex.split(line, comments=True) for line in body.splitlines()]
        lines = [shlex.split(line) for line in body.splitlines() if line.startswith(" ".join(SKILL_ROBOT))]
        robots = [c[:-1] for c in lines if c[-1] == "&"]  # '#' is its own (play_motion#3), not a comment
        for command in commands:
            if robots and command and command[0] in PELEA and command[1:2] == ["run"]:
                found[shlex.join(command)] = robots
    return found


BLOCKS = readme_blocks()
COMMANDS = [c for block in BLOCKS for c in block]
ROBOTS = readme_robots()


def _id(command: list[str]) -> str:
    return shlex.join(command[1:])


def _kind(command: list[str]) -> str:
    return command[1] if len(command) > 1 else ""


def _host_of(command: list[str]) -> list[str] | None:
    """The first ``pelea run`` of a second-terminal command's block (the session it talks to)."""
    for block in BLOCKS:
        if command in block:
            return next((c for c in block if _kind(c) == "run"), None)
    return None


# ---------------------------------------------------------------------------------------------
# The folder the commands run in, and running them
# ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def here(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("readme")
    venv = ROOT / ".venv"
    if (venv / "bin" / "pelea").exists():
        (folder / ".venv").symlink_to(venv)
    else:  # the suite run from another environment: the same CLI with this interpreter
        shim = folder / ".venv" / "bin" / "pelea"
        shim.parent.mkdir(parents=True)
        shim.write_text(f"#!/bin/sh\nexec {shlex.quote(sys.executable)} -m pelea_py.cli \"$@\"\n")
        shim.chmod(0o755)
    (folder / "scenarios").symlink_to(ROOT / "scenarios")
    (folder / "catalogues").symlink_to(ROOT / "catalogues")
    shutil.copytree(ROOT / "tests" / "own_use_case", folder / "path" / "to" / "my-use-case")
    shutil.copyfile(CORRIDOR / "domain.pddl", folder / "D.pddl")
    shutil.copyfile(CORRIDOR / "problem.pddl", folder / "P.pddl")
    return folder


def _env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PELEA_RUNS_DIR", "ROS_DOMAIN_ID")}
    env.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=str(private_domain_id()),
               PYTHONUNBUFFERED="1", BROWSER="true")
    return env


class Process:
    """One command of the README, in its own process group, its output in a file."""

    def __init__(self, command: list[str], cwd: Path, env: dict[str, str], name: str) -> None:
        self.command = command
        self.out_path = cwd / f".{name}.out"
        self.err_path = cwd / f".{name}.err"
        self._out, self._err = open(self.out_path, "wb"), open(self.err_path, "wb")
        self.process = subprocess.Popen(command, cwd=cwd, env=env, stdout=self._out, stderr=self._err,
                                        stdin=subprocess.DEVNULL, start_new_session=True)

    def output(self) -> str:
        self._out.flush()
        self._err.flush()
        return (f"$ {shlex.join(self.command)}\n--- stdout\n{self.out_path.read_text(errors='replace')}"
                f"--- stderr\n{self.err_path.read_text(errors='replace')}")

    def stdout(self) -> str:
        self._out.flush()
        return self.out_path.read_text(errors="replace")

    def wait(self, timeout: float) -> int:
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"did not finish within {timeout:g} s:\n{self.output()}") from None

    def wait_for(self, condition, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return
            if self.process.poll() is not None:
                raise AssertionError(f"ended (code {self.process.returncode}) before {what}:\n{self.output()}")
            time.sleep(0.05)
        raise AssertionError(f"no {what} within {timeout:g} s:\n{self.output()}")

    def interrupt(self) -> None:
        """Ctrl-C, as a user stops it."""
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGINT)

    def close(self) -> None:
        if self.process.poll() is None:
            for sig in (signal.SIGTERM, signal.SIGKILL):
                try:
                    os.killpg(self.process.pid, sig)
                    self.process.wait(timeout=5)
                    break
                except (ProcessLookupError, subprocess.TimeoutExpired):
                    continue
        self._out.close()
        self._err.close()


@pytest.fixture()
def start(here):
    started: list[Process] = []
    env = _env()

    def launch(command: list[str]) -> Process:
        process = Process(command, here, env, f"p{len(started)}-{os.getpid()}-{time.monotonic_ns()}")
        started.append(process)
        return process

    yield launch
    current = here / "runs" / "current-run.json"
    try:  # a session still live: its nodes, in case its launcher has to be killed
        run = json.loads(current.read_text())
        nodes = list(run["nodes"].values()) if run.get("pid") in {p.process.pid for p in started} else []
    except (OSError, ValueError, KeyError, AttributeError):
        nodes = []
    for process in started:
        process.close()
    for pid in nodes:
        if alive(pid):
            os.kill(pid, signal.SIGKILL)


def _finished(process: Process, timeout: float, code: int = 0) -> None:
    assert process.wait(timeout) == code, process.output()
    assert "Traceback" not in process.output(), process.output()


def _runs(here: Path) -> list[Path]:
    return sorted(p.parent for p in (here / "runs").glob("*/trace.jsonl"))


# ---------------------------------------------------------------------------------------------
# The tests
# ---------------------------------------------------------------------------------------------

def test_the_readme_commands_are_all_known_here():
    """A new kind of example in the README must be taught to this test, not silently skipped."""
    kinds = {_kind(c) for c in COMMANDS}
    assert kinds <= {"edit", "draw", "report", "check", "compile", "run", "pair", "serve"} | SECOND_TERMINAL, kinds
    assert {_kind(c) for c in COMMANDS} >= {"run", "check", "compile", "report", "edit", "inject"}
    assert all(_host_of(c) is not None for c in COMMANDS if _kind(c) in SECOND_TERMINAL)
    assert set(readme_make_lines()) == {"make demo", "make test", "make bench", "make soak"}  # see the docstring
    assert sum(RUN_PLACEHOLDER in c for command in COMMANDS for c in command) >= 1


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) in ("check", "compile", "draw", "pair", "serve")],
                         ids=_id)
def test_a_one_shot_command(start, here, command):
    _finished(start(command), timeout=300)  # pelea serve: a day of sessions, to the last one's goal
    if "-o" in command:
        assert (here / command[command.index("-o") + 1]).exists()
    if _kind(command) == "pair":  # the key, owner-only
        assert (here / command[-1]).stat().st_mode & 0o777 == 0o600


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "run"], ids=_id)
def test_a_session(start, here, command):
    """``pelea run`` exits 0 when the goals hold; a session with second-terminal commands in its
    block has them run while it runs, and one with skill robots has them started before it."""
    for robot in ROBOTS.get(shlex.join(command), []):
        process = start(robot)
        process.wait_for(lambda p=process: " ready in " in p.stdout(), 60, "the skill robot's servers")
    session = start(command)
    others = [c for c in COMMANDS if _kind(c) in SECOND_TERMINAL and _host_of(c) == command]
    if others:
        namespace = command[command.index("--namespace") + 1] if "--namespace" in command else ""
        current = here / "runs" / (f"current-run.{namespace}.json" if namespace else "current-run.json")

        def live() -> bool:
            try:
                return json.loads(current.read_text()).get("pid") == session.process.pid
            except (OSError, ValueError, AttributeError):
                return False

        session.wait_for(live, 60, "the session's runs/current-run.json")
        terminals = {_id(c): start(c) for c in others}
        for _name, process in terminals.items():
            if _kind(process.command) == "echo":  # until Ctrl-C: stopped once it has shown a message
                process.wait_for(lambda p=process: p.stdout().strip(), 60, "a message on the topic")
                process.interrupt()
            _finished(process, timeout=60)
            if _kind(process.command) == "inject":
                event = [word for word in process.command[2:] if word != "--namespace" and word != namespace]
                assert process.stdout().startswith(f"published {' '.join(event)}"), process.output()
            if _kind(process.command) == "status":
                assert process.stdout().startswith("phase="), process.output()
    _finished(session, timeout=180)
    assert "GOAL REACHED" in session.stdout(), session.output()
    for injected in (c for c in others if _kind(c) == "inject"):
        assert injected[2] in session.stdout(), session.output()  # the event reached the session
    if "--inject-after" in command:
        assert command[command.index("--inject-after") + 2].split()[0] in session.stdout(), session.output()


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "report"], ids=_id)
def test_a_report_of_a_run(start, here, command):
    if not _runs(here):  # run alone: make the run it reports on, with the README's first session
        _finished(start(next(c for c in COMMANDS if _kind(c) == "run")), timeout=180)
    run = _runs(here)[-1].relative_to(here)
    actual = [str(run) if word == RUN_PLACEHOLDER else word for word in command]
    process = start(actual)
    _finished(process, timeout=120)
    assert (here / command[command.index("-o") + 1]).stat().st_size > 0


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "edit"], ids=_id)
def test_the_editor_serves_until_ctrl_c(start, command):
    editor = start(command)
    editor.wait_for(lambda: "open http://127.0.0.1:" in editor.stdout(), 60, "the editor's URL")
    url = re.search(r"open (http://\S+)", editor.stdout()).group(1)
    browser = urllib.request.build_opener(urllib.request.HTTPCookieProcessor())  # the token becomes a cookie
    with browser.open(url, timeout=30) as page:
        assert page.status == 200 and b"<html" in page.read().lower()
    editor.interrupt()
    _finished(editor, timeout=30)


# ---------------------------------------------------------------------------------------------
# --set as the README writes it: the value read as the parameter's declared type
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("setting", "value"), [
    ("execution.action_timeout=5", 5.0),  # the README's: an int where the node declares a float
    ("execution.action_timeout=1e1", 10.0),
    ("decision_support.planner_timeout=2.5", 2.5),
    ("sim_robot.seed=010", 10),  # decimal, not YAML's octal
    ("monitoring.max_replans=5.0", 5),
    ("sim_robot.fail_once=correct-pose", "correct-pose"),
    ("sim_robot.fail_once=yes", "yes"),  # a text is what was typed, not YAML's true
    ("sim_robot.delay_once=correct-pose=1.50", "correct-pose=1.50"),
])
def test_a_setting_is_read_as_the_parameters_type(setting, value):
    node, name = setting.split("=", 1)[0].split(".")
    parsed = _settings([setting])[0][node][name]
    assert parsed == value and type(parsed) is type(value)


@pytest.mark.parametrize(("setting", "message"), [
    ("sim_robot.fail_once=corect-pose", "--set sim_robot.fail_once: 'corect-pose' is not an action of the robot (did "
                                        "you mean 'correct-pose'?) (actions: correct-pose, detect-patient, "),
    ("sim_robot.delay_once=correct-pose=1, finish-pos=2", "--set sim_robot.delay_once: 'finish-pos' is not an action"),
    ("sim_robot.fail_once=restore-island-1", "--set sim_robot.fail_once: 'restore-island-1' is the architecture's "
                                             "bookkeeping, which the robot never performs"),
    ("sim_robot.delay_once=correct-pose", "--set sim_robot.delay_once: 'correct-pose' is not action=seconds"),
    ("sim_robot.delay_once=correct-pose=-1", "--set sim_robot.delay_once: 'correct-pose=-1' is not action=seconds"),
])
def test_a_scripted_action_the_robot_does_not_have_is_refused_before_the_run(tmp_path, setting, message):
    """A failure test whose failure names no action of the robot would pass without its failure."""
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set", setting,
                           "--runs-dir", str(tmp_path / "runs")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.startswith(message), done.stderr
    assert not list((tmp_path / "runs").glob("*"))  # no run folder: nothing made


@pytest.mark.parametrize("setting", ["execution.action_timeout=soon", "execution.action_timeout=nan",
                                     "execution.action_timeout=", "monitoring.max_replans=2.5",
                                     "sim_robot.seed=0x1f"])
def test_a_value_of_the_wrong_kind_is_refused_as_typed(setting):
    with pytest.raises(SettingError, match=re.escape(f"--set {setting}: ")):
        _settings([setting])
