"""Many sessions on one machine, and the robot on its own host: what a care home's server sees.

``pelea serve`` runs N rehabilitation sessions at once (N = 1, 5, 10, 20 on this
2-core machine), each in its namespace and on a ROS domain of its own, ``patient-left p1`` injected
at a different step in each and robot commands of 0.3 s (as a real robot's take
time). From each session's trace: replan as seen (request → plan), event → the
corrective command (``search-patient`` on ``/robot/command``), whether it reached
its goal; from ``/proc`` while they run: the peak memory of all their processes,
per session. Then one session split over two network namespaces joined by a veth
pair (root only) beside the same session on one host, in the same run: event →
corrective command on each.

``python -m bench.many_sessions`` writes ``bench/results/many-sessions-*.json``;
``make bench`` puts the newest such file's figures in docs/performance.md.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from bench import hosts
from bench.replan import summary
from bench.saved import save
from bench.sessions import ours, request_to_plan
from pelea_py.core import topics

ROOT = Path(__file__).resolve().parents[1]
STEPS = ["identify-patient", "greet-patient", "go-to-training-area", "start-training", "execute-pose",
         "correct-pose", "finish-pose"]


def event_to_command(records: list[dict]) -> float | None:
    """Seconds from the event on /robot/events to the corrective action's command, as the trace heard them."""
    events = [r["t"] for r in records if r["topic"] == topics.ROBOT_EVENTS and "message" in r]
    if not events:
        return None
    after = [t for t, body in ours(records, topics.ROBOT_COMMAND)
             if body["step"]["name"] == "search-patient" and t > events[0]]
    return after[0] - events[0] if after else None


def _day(count: int, duration: float) -> str:
    lines = ["sessions:"]
    for number in range(count):
        lines += [f"  - name: room{number + 1}", "    model: rehabilitation",
                  f"    inject_after: [[{STEPS[number % len(STEPS)]}, patient-left p1]]",
                  f"    set: [sim_robot.command_duration={duration}]"]
    return "\n".join(lines) + "\n"


def _pelea_rss_bytes() -> int:
    """The resident memory of every pelea process on the machine (those of this benchmark only run now)."""
    total, page = 0, os.sysconf("SC_PAGE_SIZE")
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and b"pelea_py" in (entry / "cmdline").read_bytes():
                total += int((entry / "statm").read_text().split()[1]) * page
        except (OSError, ValueError, IndexError):
            continue
    return total


def concurrent(count: int, folder: Path, domain_id: int, duration: float = 0.3) -> dict:
    folder.mkdir(parents=True)
    (folder / "day.yaml").write_text(_day(count, duration))
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=str(domain_id))
    peak, done = [0], threading.Event()

    def sample() -> None:
        while not done.is_set():
            peak[0] = max(peak[0], _pelea_rss_bytes())
            time.sleep(0.5)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    started = time.monotonic()
    served = subprocess.run([sys.executable, "-m", "pelea_py.cli", "serve", "day.yaml", "--runs-dir", "runs",
                             "--timeout", "600"], cwd=folder, env=env, capture_output=True, text=True, timeout=900)
    wall = time.monotonic() - started
    done.set()
    sampler.join()
    replans, reactions, reached = [], [], 0
    for path in (folder / "runs").glob("*/trace.jsonl"):
        records = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
        replans += [seconds for seconds, _, _ in request_to_plan(records)]
        reaction = event_to_command(records)
        if reaction is not None:
            reactions.append(reaction)
        statuses = [body for _, body in ours(records, topics.STATUS)]
        reached += bool(statuses) and statuses[-1].get("outcome") == "goal-reached"
    return {"sessions": count, "reached_goal": reached, "wall_s": round(wall, 1), "exit": served.returncode,
            "replan_as_seen": summary(replans) if replans else {"n": 0},
            "event_to_command_ms": round(statistics.median(reactions) * 1000, 1) if reactions else None,
            "event_to_command_worst_ms": round(max(reactions) * 1000, 1) if reactions else None,
            "memory_per_session_mb": round(peak[0] / count / 2**20, 1)}


def two_hosts(folder: Path, domain_id: int, repetitions: int = 5) -> dict | None:
    """Event → corrective command of one session split over two network namespaces, and of the same
    session on one host, alternated; None where network namespaces cannot be made (not root)."""
    if os.geteuid() != 0 or shutil.which("ip") is None:
        return None
    try:
        with hosts.two_hosts(net=232) as made:
            split, local = [], []
            for number in range(repetitions):
                split.append(_split_session(folder / f"split{number}", made, domain_id, f"bench-{os.getpid()}-{number}"))
                local.append(_local_session(folder / f"local{number}", domain_id))
    except hosts.HostsUnavailable:
        return None
    return {"two_hosts_ms": _ms(split), "one_host_ms": _ms(local), "n": repetitions}


def _ms(samples: list[float | None]) -> dict:
    real = [s * 1000 for s in samples if s is not None]
    return {"median": round(statistics.median(real), 1), "worst": round(max(real), 1), "n": len(real)} if real else {}


ARGS = ["rehabilitation", "--set", "sim_robot.command_duration=0.3", "--timeout", "180"]


def _run(prefix: list[str], args: list[str], runs: Path, domain_id: int) -> subprocess.Popen:
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=str(domain_id),
               PELEA_RUNS_DIR=str(runs))
    return subprocess.Popen([*prefix, sys.executable, "-m", "pelea_py.cli", "run", *args], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


def _reaction(runs: Path) -> float | None:
    (trace,) = runs.glob("*/trace.jsonl")
    return event_to_command([json.loads(line) for line in trace.read_text().splitlines() if line.strip()])


def _split_session(folder: Path, made: hosts.Hosts, domain_id: int, session: str) -> float | None:
    from pelea_py.ros.seal import make_key

    folder.mkdir(parents=True)
    key = make_key(folder / "pair.key")
    common = [*ARGS, "--key", str(key), "--session", session]
    robot_side = _run(list(made.run_in(made.robot)), [*common, "--side", "robot", "--peer", made.server_address],
                      folder / "robot-runs", domain_id)
    server_side = _run(list(made.run_in(made.server)), [*common, "--side", "server", "--peer", made.robot_address,
                                                         "--inject-after", "correct-pose", "patient-left p1"],
                       folder / "server-runs", domain_id)
    server_side.wait(240)
    robot_side.wait(60)
    return _reaction(folder / "server-runs")


def _local_session(folder: Path, domain_id: int) -> float | None:
    _run([], [*ARGS, "--inject-after", "correct-pose", "patient-left p1"], folder, domain_id).wait(240)
    return _reaction(folder)


def run(counts: tuple[int, ...] = (1, 5, 10, 20), domain_id: int = 91, echo=print) -> dict:
    results: dict = {"date": time.strftime("%Y-%m-%d %H:%M:%S"), "concurrent": []}
    with tempfile.TemporaryDirectory(prefix="pelea-bench-many-") as tmp:
        for count in counts:
            result = concurrent(count, Path(tmp) / f"n{count}", domain_id)
            results["concurrent"].append(result)
            echo(f"{count} sessions at once: {result['reached_goal']} reached the goal in {result['wall_s']} s; "
                 f"replan as seen p50 {result['replan_as_seen'].get('median_ms')} ms, worst "
                 f"{result['replan_as_seen'].get('max_ms')}; event -> command p50 {result['event_to_command_ms']} ms; "
                 f"{result['memory_per_session_mb']} MB per session")
        results["two_hosts"] = two_hosts(Path(tmp) / "hosts", domain_id)
        echo(f"event -> command, split over two hosts and on one: {results['two_hosts']}")
    return results


def main() -> int:
    counts = tuple(int(n) for n in sys.argv[1:]) or (1, 5, 10, 20)
    save("many-sessions", run(counts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
