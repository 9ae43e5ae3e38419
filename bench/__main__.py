"""``make bench``: every benchmark in one process and one run; JSON and a Markdown table out."""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path

from bench import architecture, compile_growth, replan, sessions

ROOT = Path(__file__).resolve().parents[1]


def machine() -> dict:
    cpu = "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "system": platform.platform()}


def main() -> int:
    if len(sys.argv) == 3 and sys.argv[1] == "--report":  # re-render the table of an earlier run
        (ROOT / "docs" / "performance.md").write_text(report(json.loads(Path(sys.argv[2]).read_text())))
        return 0
    quick = "--quick" in sys.argv
    results = {"machine": machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S")}
    results["replan"] = replan.run(repetitions=5 if quick else 20)
    results["sessions"] = sessions.run()
    results["compile"] = compile_growth.run(repetitions=1 if quick else 3)
    results["architecture"] = architecture.run(repetitions=10 if quick else 30)
    out = ROOT / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"bench-{time.strftime('%Y%m%d-%H%M%S')}.json"
    path.write_text(json.dumps(results, indent=2))
    (ROOT / "docs" / "performance.md").write_text(report(results))
    print(f"results: {path}; table: docs/performance.md")
    return 0


#: What a docstring once said in numbers: the measurements behind the code's shape.
DESIGN_FACTS = (
    "rclpy's `RcutilsLogger` finds its caller with `inspect.getframeinfo`: 1.7 ms a line in a node that has "
    "loaded unified-planning (~1500 modules), hence `pelea_py/ros/node_log.py`.",
    "Importing unified-planning takes ~1.6 s, 1.1 s of it ConfigSpace and scipy.stats, which pelea never uses: "
    "`pelea_py/core/deferred_imports.py` defers that import. Reading the PDDL after it: ~0.7 s (1–1.3 s on a busy "
    "machine), so monitoring and the robot make their topics first.",
    "Checking a payload field by field took 2.3 ms for a 200-fact state; one reader per type, made once, is what "
    "`pelea_py/core/codec.py` does.",
    "Monitoring's JSON of the plan and the belief: 0.1–0.2 ms a conversion, made once per value; a prediction "
    "(one simulated action) ~1 ms, sent after the authorization.",
    "A node's memory appends one short line per message taken: ~0.1 ms.",
    "Kairos: 2–4 ms to plan a rehabilitation recovery, 0.2 ms to validate it; a planner started through "
    "unified-planning 0.3–0.9 s. `Planner.solve()` ends on 5 ms ticks; `Search.next_plan` waits whole "
    "milliseconds (0.9 ms asked: none); destroying a search frees its state space in 1.2–1.6 ms on IPC blocks "
    "10 and 12 (after the answer is out). The rehabilitation's recoveries are proven optimal within 0.5 ms of "
    "the first plan.",
    "The pure-Python YAML emitter took 6.5 of 7.4 s of a 10 000-state compilation: `compiler/yaml_text.py` uses "
    "libyaml.",
    "Every node of a run exits on SIGTERM within 0.8–1.3 s (launcher included); Ctrl-C ends a run in under 2 s.",
    "The robot senses every 50 ms until the session starts: at its usual 0.5 s period, the first reading cost up "
    "to 0.5 s of every start.",
    "Ten rehabilitation sessions at once on one ROS domain (sixty participants discovering each other, 0.3 s "
    "commands): Fast DDS logged `RTPS_TRANSPORT_SHM Error … open_and_lock_file failed` in ten node logs and 4 of "
    "10 sessions reached their goal in 338 s (the others never got a plan, kept timing out on their first action, "
    "or had a trace deaf to all but plans); a machine-wide lock around participant creation changed nothing; on a "
    "domain each (what `pelea serve` does), 10 of 10 in 35 s with no such error, with or without the lock.",
    "A split run's link down for 3 s: with Fast DDS's default 3 s writer heartbeat, a dispatch sent as the link "
    "came back reached the robot's host 1.2 s late, past its action's time-out; with 200 ms "
    "(`ros/fastdds_split_profile.xml`), on time.",
    "A flood on every topic (the robustness test's intruder) delayed a hop of the session by up to 5.4 s: the "
    "stall watch waits 8 s before it calls a node deaf, under execution's default 10 s action time-out.",
    "Under that flood the run's trace, the one reader of every topic, fell up to 6 s behind; a reader hands on a "
    "writer's samples in order, so one refused while it was full holds the later ones until the writer's next "
    "heartbeat: the trace closed 0.08 s after the flood's last message lacked the session's last four results in "
    "1 of 6 runs of the robustness tests, and dispatches still came 0.47 s after it once the end waited 3.5 s "
    "past a flood's last message (`REDELIVERY` in `pelea_py/app/session.py`).",
    "rclpy's logger finds its caller before it looks at `throttle_duration_sec`: the ros driver's throttled "
    "progress line cost 1.7 ms at each feedback message of the skill robot's 50 Hz servers. With the feedback "
    "read only when a line is due, the ros driver's event → corrective goal accepted is p50 18.8 / p90 21.5 ms "
    "(10 sessions) and 18.0 / 23.9 ms (20 sessions); the driver as it was, measured the same way right after "
    "them: 20.0 / 26.7 ms (10 sessions, `bench/results/as-it-was-ros-driver-20261225-021804.json`; a run the "
    "day before: 22.5 / 37.5).",
    "CI once saw a robot node outlive its SIGKILLed launcher by 60 s without a word from its exit guard "
    "(a thread that needs the interpreter lock): the guard now re-arms faulthandler's lock-free watchdog.",
)


def report(results: dict) -> str:
    m = results["machine"]
    seen = results["sessions"]
    lines = ["# Performance", "",
             f"Measured by `make bench` on {results['date']}: {m['cpu']}, {m['cores']} cores, Python {m['python']}.",
             "All figures come from that one run. Raw numbers: `bench/results/`.", "",
             "## Replanning as a user sees it", "",
             "Whole `pelea run` sessions of the rehabilitation use case, one per moment: `patient-left p1` "
             "injected right after each step of the nominal plan, and each action failing on its first run. "
             "Every replan request → plan is timed from the trace (the observer's receive times), cold: "
             "nothing is planned ahead.", "",
             "| sessions | replans | p50 (ms) | p90 (ms) | worst (ms) | served by |", "|---|---|---|---|---|---|"]
    for target, stats in seen["by_target"].items():
        served = sorted({r["engine"] for r in seen["replan_as_seen"] if r["target"] == target})
        lines.append(f"| {target} | {stats['n']} | {stats.get('median_ms')} | {stats.get('p90_ms')} | "
                     f"{stats.get('max_ms')} | {', '.join(served)} |")
    first = seen["first_dispatch"]
    under = ", ".join(f"{r['case']} ({r['speedup_median']}×)" for r in results["replan"] if r["speedup_median"] < 50) or "none"
    lines += ["", f"`pelea run` → first dispatch over the same {first['n']} sessions: p50 {first.get('median_s')} s, "
              f"worst {first.get('max_s')} s. Where it goes (sessions traced by hand): the CLI checks and "
              "compiles the model and writes the run folder in about 0.6 s, then starts the six nodes before "
              "its own trace (which is ready in a tenth of a second). On two cores the light nodes have "
              "imported rclpy and made their topics by about 1.3–1.6 s; monitoring and the simulated robot "
              "also import unified-planning and read the PDDL (0.7 s alone, 1–1.3 s on a busy machine), so "
              "they start first and make their topics before that parse: DDS discovery goes on in its own "
              "threads meanwhile. Monitoring starts the session once every node is discovered, the trace "
              "has matched every topic (+0.25 s to settle) and the robot has sensed once — it senses every "
              "50 ms until the session starts (at its usual 0.5 s period, the first reading cost up to "
              "0.5 s). Before these changes the first dispatch came at 3.2 s (p50 of five runs); Fast DDS "
              "announces a new participant every 50 ms for 3 s, so a late one is found at once.", "",
              "## Replan latency in decision support (state in → plan out)", "",
              "The same states planned by decision support's planner and by a cold `OneshotPlanner` call, "
              "with each plan's length. Decision support takes Kairos' first plan the moment it is found "
              "(`Search.next_plan`) and waits for a better one for a quarter of the time the first took "
              "(at least 1 ms), the window opening again with each better plan, and validates each plan "
              "meanwhile (`kairos.validate`, 0.15–0.2 ms for a 39-step recovery; `validate_plan`, which "
              "reads the domain again, took 0.45 ms). `Search.next_plan` waits whole milliseconds only "
              "(asked 0.9 ms, it waits none at all), so the window is rounded to the nearest one; "
              "`Planner.solve()` and `stop_after_no_improvement` end only on Kairos' 5 ms ticks (a 1.7 ms "
              "search returned after 5.2 ms). A search's state space is freed when the search object is "
              "destroyed — 1.2 ms for IPC blocks 10, 1.6 ms for blocks 12 — so decision support destroys it "
              "once its answer is published (`PlannerChain.release`); this table times the answer, as "
              "decision support gives it, and frees the search after each one, untimed. Under 50× in this "
              f"run: {under}. On IPC blocks 12, Kairos' first plan alone takes about 10 ms against Fast "
              "Downward's 400 ms; none of Kairos' search presets finds a first plan for blocks 12 in under "
              "8.9 ms (`ff`, 64 steps; `lama` 10.2 ms, `eager-lama` 12.7 ms, `ehc` 38 ms, `novelty` 28 ms; "
              "the seed changes nothing), nor do two search threads help. `eager-lama` finds the 39-step "
              "recovery of the reaction's model first, where the default finds a 40-step plan and then "
              "the 39-step one 0.8 ms later, but it is slower on IPC logistics 10 and 12 (12.8 against "
              "5 ms) and on blocks: the default stays. Where the 10 ms go (Kairos' own statistics, blocks 12): "
              "8.5 ms of search for 249 states expanded, 0.8 ms grounding, 0.7 ms translation; a search whose "
              "goal already holds still takes 2.5–3 ms with nothing expanded, and `perf` puts 35–40% of "
              "Kairos' time in the C library's malloc and free (its tunables gain 0–8%; no other allocator "
              "is installable here). The one other in-process planner on the package index, `lapkt` 0.2.1, "
              "grounds through Tarski in Python only: slower per request than Kairos' whole answer.", "",
              "| case | ours p50 / worst (ms) | served by | steps | OneshotPlanner p50 (ms) | engine | steps | "
              "speed-up (p50) |", "|---|---|---|---|---|---|---|---|"]
    for r in results["replan"]:
        f, o = r["fast_path"], r["oneshot"]
        lines.append(f"| {r['case']} | {f['median_ms']:.2f} / {f['max_ms']:.2f} | {f['served_by']} | "
                     f"{f['plan_length']} | {o['median_ms']:.1f} | {o['engine']} | {o['plan_length']} | "
                     f"{r['speedup_median']}× |")
    a = results["architecture"]
    reaction, overhead = a["reaction"], a["overhead"]
    lines += ["", "## Across the node processes", "",
              "| measure | p50 | p90 | n |", "|---|---|---|---|",
              f"| event on `/robot/events` → corrective action on `/robot/command` | {reaction['median_ms']} ms | "
              f"{reaction['p90_ms']} ms | {reaction['n']} |",
              f"| architecture overhead per action (robot time zero) | {overhead['median_ms_per_action']} ms | "
              f"{overhead['p90_ms_per_action']} ms | {overhead['actions']} |",
              "", "The reaction is measured in a twelve-pose rehabilitation session with instantaneous robot "
              "commands: `patient-left p1` is published at the fourth pose after each recovery, 30 times "
              "in one session. Its path (every node's send and receive stamped, one session): the robot "
              "applies the event and senses; monitoring, which waits for the result of the action in "
              "flight (its sensed state says what that action left behind), asks for a plan when that "
              "result comes (~5 ms after the event: the command of that action was on its way when the "
              "event was published); decision support plans the 39-step recovery (3.5 ms in the session, "
              "window and validation included; 0.15 ms to read the request, 0.25 ms to keep the answer, "
              "0.2 ms to write it); monitoring reads the plan (0.3 ms) and authorizes its first step 0.4 ms "
              "later; then dispatch and command. A hop between two idle processes takes 0.2 ms; here the "
              "two cores are shared by seven processes, a publish wakes every reader of its topic in turn "
              "(0.1–1 ms, the publisher preempted by the readers it wakes) and a hop takes 0.3–2 ms. "
              "Measured changes on the way from 41 ms: payloads read and written by per-type converters "
              "(a 200-fact state: 2.4 → 0.4 ms to read), rclpy's EventsExecutor instead of the Python one, "
              "no `/rosout`, the predicted state computed after the authorization is out and reused for "
              "the result, node memory as an appended journal of what changed (a renamed temporary file "
              "cost 0.3–1 ms at every action; writing the whole memory at each action cost the robot and "
              "decision support more as the session grew: 16 kept plans were 2 ms a line), log lines "
              "written through rcutils directly (rclpy's logger looks its caller up among every loaded "
              "module: 1.7 ms a line, now 0.008 ms), the plan and belief converted to JSON once per value "
              "for monitoring's memory, a finished search destroyed after the answer is out.",
              "", f"Recovery plans served by: {reaction['plans_served_by']}.",
              "", "## What was removed, and why", "",
              "Decision support used to answer from a plan library (recoveries planned ahead by a helper "
              "process), then a Fast Downward kept warm, then the planner call. With every request planned "
              "cold in a few milliseconds, the library's only effect was the race the user saw: an answer in "
              "0.01 ms when the helper had been faster than the event, a cold planner call of 0.3–1.8 s when "
              "not. The library, the helper process, the warm Fast Downward and monitoring's \"ask ahead\" path "
              "are gone: one planning module, one path, the times above for every request.",
              "", "## Compile time against model size", "",
              "| states | compile (s) | µs per state |", "|---|---|---|"]
    for c in results["compile"]:
        lines.append(f"| {c['states']} | {c['median_s']:.4f} | {c['us_per_state']} |")
    lines += many_sessions_section(ROOT / "bench" / "results")
    lines += ros_driver_section(ROOT / "bench" / "results")
    lines += layout_section(ROOT / "bench" / "results")
    lines += ["", "## Targets, judged on this run", "", "| target | measured | met |", "|---|---|---|"]
    for label, measured, met in targets(results):
        lines.append(f"| {label} | {measured} | {'yes' if met else '**no**'} |")
    lines += ["", "## Measured facts the code is shaped by", "",
              "Measured on this machine when each change was made (not re-run by `make bench`); the code's "
              "docstrings say what each choice does and why, and point here for the figures.", "",
              *(f"- {fact}" for fact in DESIGN_FACTS)]
    return "\n".join(lines) + "\n"


def many_sessions_section(results_dir: Path) -> list[str]:
    """The newest ``python -m bench.many_sessions`` run (a run of its own: it takes minutes), if any."""
    found = sorted(results_dir.glob("many-sessions-*.json"))
    if not found:
        return []
    many = json.loads(found[-1].read_text())
    lines = ["", "## Many sessions on one machine", "",
             f"Measured by `python -m bench.many_sessions` on {many['date']} (a run of its own): N rehabilitation "
             "sessions at once through `pelea serve`, each in its namespace and on a ROS domain of its own, `patient-left p1` "
             "at a different step in each, robot commands of 0.3 s. Event → command includes the wait for the "
             "action in flight (monitoring asks for the recovery when its result comes; the reaction below is "
             "measured with instantaneous commands). Memory: the peak resident memory of every pelea process "
             "while they ran (shared libraries counted in each), divided by N. Before each session had a domain "
             "of its own, ten on one domain reached their goal 4 times in 10 (see the measured facts).", "",
             "| sessions | reached goal | wall (s) | replan as seen p50 / worst (ms) | event → command p50 / worst (ms) "
             "| memory per session (MB) |", "|---|---|---|---|---|---|"]
    for row in many["concurrent"]:
        seen = row["replan_as_seen"]
        lines.append(f"| {row['sessions']} | {row['reached_goal']} | {row['wall_s']} | {seen.get('median_ms')} / "
                     f"{seen.get('max_ms')} | {row['event_to_command_ms']} / {row['event_to_command_worst_ms']} | "
                     f"{row['memory_per_session_mb']} |")
    hosts = many.get("two_hosts")
    if hosts:
        lines += ["", f"The robot on its own host (two network namespaces joined by a veth pair, {hosts['n']} sessions "
                  "each, alternated in the same run): event → corrective command p50 "
                  f"{hosts['two_hosts_ms'].get('median')} ms (worst {hosts['two_hosts_ms'].get('worst')}) split over two "
                  f"hosts, {hosts['one_host_ms'].get('median')} ms (worst {hosts['one_host_ms'].get('worst')}) on one."]
    return lines


def ros_driver_section(results_dir: Path) -> list[str]:
    """The newest ``python -m bench.ros_driver`` run: the ros driver's event → corrective goal beside sim's."""
    found = sorted(results_dir.glob("ros-driver-*.json"))
    if not found:
        return []
    run = json.loads(found[-1].read_text())
    ros, sim = run["ros"], run["sim"]
    met = "yes" if (ros.get("median_ms") or float("inf")) <= 20 else "**no**"
    return ["", "## A ROS 2 robot: the ros driver beside the simulated robot", "",
            f"Measured by `python -m bench.ros_driver` on {run['date']}: {run['repetitions']} rehabilitation sessions "
            "on each driver, alternated. `ros`: the skill robot's person tracker stops listing the patient at the "
            "start of the second pose → the skill robot accepts the corrective action's first goal (the pose's goal "
            "cancelled on the way). `sim`: `patient-left p1` on `/robot/events` after the same dispatch → the "
            "corrective command on `/robot/command` (the simulated robot has no server to accept it), with "
            "`monitoring.stop_on_event` as `--robot` sets it.", "",
            "| driver | sessions measured | p50 (ms) | p90 (ms) | worst (ms) |", "|---|---|---|---|---|",
            f"| ros: event → corrective goal accepted by its server | {ros['n']} | {ros.get('median_ms')} | "
            f"{ros.get('p90_ms')} | {ros.get('max_ms')} |",
            *([f"| ros: event → corrective command on /robot/command | {run['ros_command']['n']} | "
               f"{run['ros_command'].get('median_ms')} | {run['ros_command'].get('p90_ms')} | "
               f"{run['ros_command'].get('max_ms')} |"] if "ros_command" in run else []),
            f"| sim: event → corrective command | {sim['n']} | {sim.get('median_ms')} | {sim.get('p90_ms')} | "
            f"{sim.get('max_ms')} |", "",
            *(["The middle row spans what the sim row spans (the event to the corrective command, as the run's trace "
               "heard the command) on the ros driver's sessions: what the goal's way to its server and its acceptance "
               "add is the difference of the first two rows. On the ros path the event comes as a typed message from "
               "the robot's own tracker (one hop more), and the goal of the step in flight is cancelled on its "
               "server on the way."] if "ros_command" in run else []),
            "",
            f"Target: the ros driver's event → corrective goal accepted p50 ≤ 20 ms: {met}."]


def layout_section(results_dir: Path) -> list[str]:
    """The newest ``python -m bench.layout`` run: the layout engine beside positions written in the model."""
    found = sorted(results_dir.glob("layout-*.json"))
    if not found:
        return []
    run = json.loads(found[-1].read_text())
    met = all(f["engine"]["median_ms"] <= run["target_ms"] for f in run["flows"])
    lines = ["", "## The diagram's layout", "",
             f"Measured by `python -m bench.layout` on {run['date']}, {run['repetitions']} layouts of each shipped "
             "flow, alternated with the same flow drawn from positions written in the model. The engine (ELK's layered "
             "layout in an embedded V8, `pelea_py/layout`) is what `pelea draw` and the editor run on a model without "
             "positions; one layout tries each level (the whole flow, each island) as a row and as a column. Starting "
             f"the engine: {run['engine_start_ms']} ms, once per process.", "",
             "| flow | boxes / groups / arrows | engine p50 / worst (ms) | positions written p50 / worst (ms) |",
             "|---|---|---|---|"]
    for f in run["flows"]:
        lines.append(f"| {f['scenario']} | {f['boxes']} / {f['groups']} / {f['arrows']} | {f['engine']['median_ms']} / "
                     f"{f['engine']['max_ms']} | {f['by_hand']['median_ms']} / {f['by_hand']['max_ms']} |")
    return lines + ["", f"Target: a layout p50 ≤ {run['target_ms']:g} ms on every shipped flow (an edit's redraw): "
                    f"{'yes' if met else '**no**'}."]


def targets(results: dict) -> list[tuple[str, str, bool]]:
    seen = results["sessions"]["summary"]
    ipc = [r["fast_path"]["median_ms"] for r in results["replan"] if r["case"].startswith("IPC")]
    ipc_median = sorted(ipc)[len(ipc) // 2]
    slowest = min(r["speedup_median"] for r in results["replan"])
    longer = [r["case"] for r in results["replan"] if r["case"].startswith("rehabilitation")
              and r["fast_path"]["plan_length"] > r["oneshot"]["plan_length"]]
    reaction = results["architecture"]["reaction"]["median_ms"] or float("inf")
    first = results["sessions"]["first_dispatch"].get("median_s", float("inf"))
    largest = results["compile"][-1]
    return [
        ("replan as seen (every step, event and failure): p50 ≤ 5 ms", f"{seen['median_ms']} ms", seen["median_ms"] <= 5),
        ("replan as seen: worst ≤ 20 ms", f"{seen['max_ms']} ms", seen["max_ms"] <= 20),
        ("IPC logistics and blocks up to 12, perturbed: p50 ≤ 15 ms", f"{ipc_median} ms", ipc_median <= 15),
        ("≥ 50× faster than a cold OneshotPlanner, every case", f"min {slowest}×", slowest >= 50),
        ("rehabilitation plans no longer than the reference planner's", ", ".join(longer) or "none longer", not longer),
        ("event → corrective command p50 ≤ 15 ms", f"{reaction:.1f} ms", reaction <= 15),
        ("`pelea run` → first dispatch p50 ≤ 3 s", f"{first} s", first <= 3),
        (f"compile {largest['states']} states < 5 s", f"{largest['median_s']:.2f} s", largest["median_s"] < 5),
    ]


if __name__ == "__main__":
    sys.exit(main())
