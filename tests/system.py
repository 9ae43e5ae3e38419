"""Driving real ``pelea run`` processes from tests, and reading their traces.

Every session runs in its own process group, on a private ROS domain with
localhost-only discovery, with its run folder under the test's tmp_path; the
fixture stops whatever is left (SIGTERM, wait, SIGKILL) — only our own
processes, by their group id.
"""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from pelea_py.core.codec import MessageError
from pelea_py.core.topics import TOPICS
from pelea_py.core.trace import told_once
from pelea_py.ros.envelope import decode

_domains = itertools.count()


def private_domain_id() -> int:
    """A ROS domain no other test of this run uses (1..100)."""
    return 1 + (os.getpid() * 7 + next(_domains)) % 100


def session_env(runs: Path, domain_id: int) -> dict[str, str]:
    env = dict(os.environ)
    env.update(
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        ROS_DOMAIN_ID=str(domain_id),
        PELEA_RUNS_DIR=str(runs),
        PYTHONUNBUFFERED="1",
    )
    return env


class Session:
    """One ``pelea run`` process and its trace."""

    def __init__(self, tmp_path: Path, args: list[str], prefix: tuple[str, ...] = (),
                 domain_id: int | None = None) -> None:
        """``prefix``: what runs ``pelea`` (``ip netns exec NS``: on another "host"); ``domain_id``: a
        domain of the caller's (two sessions that must share one), else a private one."""
        self.runs = tmp_path / "runs"
        self.env = session_env(self.runs, domain_id if domain_id is not None else private_domain_id())
        tmp_path.mkdir(parents=True, exist_ok=True)
        self.output_path = tmp_path / "pelea-run.out"
        self._output = open(self.output_path, "wb")
        self._nodes: dict[str, int] = {}
        self.process = subprocess.Popen(
            [*prefix, sys.executable, "-m", "pelea_py.cli", "run", *args],
            env=self.env,
            stdout=self._output,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )

    # -- the trace ---------------------------------------------------------------------
    def trace_path(self) -> Path | None:
        found = sorted(self.runs.glob("*/trace.jsonl"))
        return found[0] if found else None

    def records(self) -> list[dict]:
        path = self.trace_path()
        if path is None:
            return []
        text = path.read_text(encoding="utf-8")
        # A live run's trace: its last line may be half written yet; only the lines it has ended are read.
        lines = text[: text.rfind("\n") + 1].splitlines()
        return [json.loads(line) for line in lines if line.strip()]

    def bodies(self, topic: str) -> list[dict]:
        """The payloads this run's nodes exchanged on ``topic``, each once (refused, malformed and repeated
        messages left out)."""
        records = self.records()
        started = next((r for r in records if r.get("topic") == "launcher" and r.get("started")), {})
        return [r["message"]["body"] for r in told_once(records, started.get("session", ""))
                if r["topic"] == topic and _well_formed(topic, r["message"])]

    def rejected(self, topic: str | None = None) -> list[dict]:
        """The trace's records of messages the run refused (a stranger's, forged or replayed)."""
        return [r for r in self.records() if "rejected" in r and topic in (None, r["topic"])]

    def dispatched(self) -> list[str]:
        return [d["step"]["name"] for d in self.bodies("/pelea/action_dispatch")]

    def plans(self) -> list[dict]:
        return [p for p in self.bodies("/pelea/plan") if p["status"] == "solved"]

    def wait_for(self, predicate, timeout: float = 60.0, what: str = "condition") -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            if self.process.poll() is not None:
                raise AssertionError(f"pelea run ended (code {self.process.returncode}) before {what}:\n{self.output()}")
            time.sleep(0.05)
        raise AssertionError(f"timed out waiting for {what}:\n{self.output()}")

    def wait_for_dispatch(self, action: str, timeout: float = 60.0) -> None:
        self.wait_for(lambda: action in self.dispatched(), timeout, f"dispatch of {action}")

    # -- the process ---------------------------------------------------------------------
    def wait(self, timeout: float = 120.0) -> int:
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"pelea run did not finish within {timeout} s:\n{self.output()}") from None

    def output(self) -> str:
        if not self._output.closed:
            self._output.flush()
        return self.output_path.read_text(errors="replace")

    def cli(self, *args: str, timeout: float = 30.0) -> subprocess.CompletedProcess:
        """Another ``pelea`` command from a second terminal, on the same runs folder and domain."""
        return subprocess.run(
            [sys.executable, "-m", "pelea_py.cli", *args],
            env=self.env, capture_output=True, text=True, timeout=timeout,
        )

    def node_log(self, name: str) -> str:
        """What node ``name`` wrote to its log in this session's run folder (empty if none yet)."""
        return "".join(p.read_text(errors="replace") for p in sorted(self.runs.glob(f"*/logs/{name}.log")))

    def node_pids(self) -> dict[str, int]:
        path = self.runs / "current-run.json"
        try:
            self._nodes.update(json.loads(path.read_text())["nodes"])
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            pass
        return dict(self._nodes)

    def close(self) -> None:
        self.node_pids()
        if self.process.poll() is None:
            _signal(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                _signal(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=5)
        for pid in self._nodes.values():  # only if the launcher itself was killed
            if alive(pid):
                _signal(pid, signal.SIGKILL)
        self._output.close()


def session_to_its_goal(tmp_path: Path, args: list[str], timeout: float = 120.0) -> Session:
    """``pelea run ARGS`` to its end, which must be the goal (exit 0); the finished session, to read."""
    run = Session(tmp_path, args)
    try:
        assert run.wait(timeout) == 0, run.output()
    finally:
        run.close()
    return run


def _well_formed(topic: str, envelope: dict) -> bool:
    try:
        decode(json.dumps(envelope), TOPICS[topic])
    except MessageError:
        return False
    return True


def _signal(group: int, sig: int) -> None:
    try:
        os.killpg(group, sig)
    except ProcessLookupError:
        pass


def alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie."""
    try:
        status = Path(f"/proc/{pid}/stat").read_text().split()[2]
    except (FileNotFoundError, IndexError):
        return False
    return status != "Z"
