"""Replanning as a user sees it: whole ``pelea run`` sessions, one per moment of the plan.

For the rehabilitation use case (numeric and classical targets), one session per
step of the nominal plan with ``patient-left p1`` injected right after that step's
dispatch, and one session per action with that action's first run failing. Every
replan request → plan time is read from the session's trace (the observer's
receive times of ``/pelea/replan_request`` and of the ``/pelea/plan`` answering
it), cold: nothing is planned ahead. The same sessions give ``pelea run`` → first
dispatch (process start to the first ``/pelea/action_dispatch`` in the trace).
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.replan import summary
from pelea_py.core import topics
from pelea_py.core.trace import told_once
from pelea_py.core.usecase import UseCaseInfo

ROOT = Path(__file__).resolve().parents[1]


def _session(args: list[str], runs: Path, domain_id: int, timeout: float = 180.0) -> tuple[int, float, list[dict]]:
    """Run ``pelea run ARGS``; return its exit code, its start (wall clock) and the trace records."""
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=str(domain_id),
               PELEA_RUNS_DIR=str(runs))
    started = time.time()
    process = subprocess.Popen([sys.executable, "-m", "pelea_py.cli", "run", *args], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        code = process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGTERM)
        code = process.wait(timeout=10)
    traces = sorted(runs.glob("*/trace.jsonl"), key=lambda p: p.stat().st_mtime)
    records = [json.loads(line) for line in traces[-1].read_text().splitlines() if line.strip()] if traces else []
    return code, started, records


def ours(records: list[dict], topic: str) -> list[tuple[float, dict]]:
    session = next((r["message"].get("session") for r in records if r["topic"] == topics.STATUS
                    and "message" in r and "rejected" not in r), None)
    return [(r["t"], r["message"]["body"]) for r in told_once(records, session or "") if r["topic"] == topic]


def request_to_plan(records: list[dict]) -> list[tuple[float, str, int]]:
    """(seconds, engine, steps) of every replan: request first seen → its plan first seen."""
    asked: dict[int, float] = {}
    for t, body in ours(records, topics.REPLAN_REQUEST):
        asked.setdefault(body["request_id"], t)
    answered, seen = [], set()
    for t, body in ours(records, topics.PLAN):
        ident = body["request_id"]
        if ident in asked and ident not in seen and ident > 1:  # request 1 is the initial plan
            seen.add(ident)
            answered.append((t - asked[ident], body["engine"], len(body["steps"])))
    return answered


def first_dispatch(records: list[dict], started: float) -> float | None:
    times = [t for t, _ in ours(records, topics.ACTION_DISPATCH)]
    return min(times) - started if times else None


def run(domain_id: int = 83, echo=print) -> dict:
    results: dict = {"replan_as_seen": [], "first_dispatch_s": []}
    with tempfile.TemporaryDirectory(prefix="pelea-bench-sessions-") as tmp:
        folder = Path(tmp)
        count = 0
        for target in ("numeric", "classical"):
            base = ["rehabilitation", "--target", target, "--timeout", "120",
                    "--set", "sim_robot.command_duration=0.05"]
            code, started, records = _session(base, folder / f"nominal-{target}", domain_id)
            steps = [(s["name"], s["args"]) for _, p in ours(records, topics.PLAN) for s in p["steps"]]
            results["first_dispatch_s"].append(first_dispatch(records, started))
            (usecase,) = (folder / f"nominal-{target}").glob("*/compiled/usecase.yaml")
            info = UseCaseInfo.load(usecase)  # --inject-after names a step as the robot gets it
            moments: list[tuple[str, list[str]]] = []
            occurrences: dict[tuple, int] = {}
            for name, args in steps:
                shown = tuple([name, *info.robot_args(name, args)])
                occurrences[shown] = occurrences.get(shown, 0) + 1
                moments.append((f"{' '.join(shown)}#{occurrences[shown]}", ["--inject-after",
                                f"{' '.join(shown)}#{occurrences[shown]}", "patient-left p1"]))
            for name in dict.fromkeys(n for n, _ in steps):
                moments.append((f"{name} fails", ["--set", f"sim_robot.fail_once={name}"]))
            for label, extra in moments:
                count += 1
                code, started, records = _session(base + extra, folder / f"s{count}", domain_id)
                results["first_dispatch_s"].append(first_dispatch(records, started))
                for seconds, engine, length in request_to_plan(records):
                    results["replan_as_seen"].append({"target": target, "moment": label, "seconds": seconds,
                                                      "engine": engine, "steps": length, "exit": code})
                echo(f"session {count} ({target}, {label}): exit {code}")
    samples = [r["seconds"] for r in results["replan_as_seen"]]
    results["summary"] = summary(samples)
    results["by_target"] = {t: summary([r["seconds"] for r in results["replan_as_seen"] if r["target"] == t])
                            for t in ("numeric", "classical")}
    starts = [s for s in results["first_dispatch_s"] if s is not None]
    results["first_dispatch"] = {"n": len(starts), "median_s": round(statistics.median(starts), 3),
                                 "max_s": round(max(starts), 3)} if starts else {"n": 0}
    echo(f"replan as seen: {results['summary']}; pelea run -> first dispatch: {results['first_dispatch']}")
    return results
