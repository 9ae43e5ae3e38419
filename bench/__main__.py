"""``make bench``: every benchmark in one process and one run; JSON and a Markdown table out."""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path

from bench import architecture, compile_growth, replan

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
    results["compile"] = compile_growth.run(repetitions=1 if quick else 3)
    results["architecture"] = architecture.run(repetitions=10 if quick else 30)
    out = ROOT / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"bench-{time.strftime('%Y%m%d-%H%M%S')}.json"
    path.write_text(json.dumps(results, indent=2))
    (ROOT / "docs" / "performance.md").write_text(report(results))
    print(f"results: {path}; table: docs/performance.md")
    return 0


def report(results: dict) -> str:
    m = results["machine"]
    lines = ["# Performance", "",
             f"Measured by `make bench` on {results['date']}: {m['cpu']}, {m['cores']} cores, Python {m['python']}.",
             "All figures of one table come from the same run. Raw numbers: `bench/results/`.", "",
             "## Replan latency (state in → plan out)", "",
             "| case | warm path p50 / p90 (ms) | served by | OneshotPlanner p50 / p90 (ms) | engine | speed-up (p50) |",
             "|---|---|---|---|---|---|"]
    for r in results["replan"]:
        f, o = r["fast_path"], r["oneshot"]
        lines.append(f"| {r['case']} | {f['median_ms']:.2f} / {f['p90_ms']:.2f} | {f['served_by']} | "
                     f"{o['median_ms']:.1f} / {o['p90_ms']:.1f} | {o['engine']} | {r['speedup_median']}× |")
    a = results["architecture"]
    reaction, overhead = a["reaction"], a["overhead"]
    lines += ["", "A `plan-library` answer was planned ahead by the real planner (a helper process, while the "
              "robot was busy) and simulated with unified-planning from exactly that state while decision "
              "support was idle: what is timed is the lookup. `fast-downward-warm` is Fast Downward's search "
              "on the task translated once. Both fall back to the plain call when they cannot serve.",
              "", "## Across the node processes", "",
              "| measure | p50 | p90 | n |", "|---|---|---|---|",
              f"| event on `/robot/events` → corrective action on `/robot/command` | {reaction['median_ms']} ms | "
              f"{reaction['p90_ms']} ms | {reaction['n']} |",
              f"| architecture overhead per action (robot time zero) | {overhead['median_ms_per_action']} ms | "
              f"{overhead['p90_ms_per_action']} ms | {overhead['actions']} |",
              "", "The reaction is measured in a twelve-pose rehabilitation session with instantaneous robot "
              "commands: `patient-left p1` is published at the fourth pose after each recovery, 30 times "
              "in one session. Monitoring may see the event while the action in flight ends; it then asks "
              "for the recovery at once and uses it only if the action's result leaves that very state.",
              "", f"Recovery plans served by: {reaction['plans_served_by']}.",
              "", "## Compile time against model size", "",
              "| states | compile (s) | µs per state |", "|---|---|---|"]
    for c in results["compile"]:
        lines.append(f"| {c['states']} | {c['median_s']:.4f} | {c['us_per_state']} |")
    lines += ["", "## Targets (issue 4), judged on this run", "", "| target | measured | met |", "|---|---|---|"]
    for label, measured, met in targets(results):
        lines.append(f"| {label} | {measured} | {'yes' if met else '**no**'} |")
    return "\n".join(lines) + "\n"


def targets(results: dict) -> list[tuple[str, str, bool]]:
    rehab = [r["fast_path"]["median_ms"] for r in results["replan"] if r["case"].startswith("rehabilitation")]
    slowest = min(r["speedup_median"] for r in results["replan"])
    reaction = results["architecture"]["reaction"]["median_ms"] or float("inf")
    largest = results["compile"][-1]
    return [
        ("replan p50 ≤ 10 ms, rehabilitation, both islands", f"max {max(rehab):.2f} ms", max(rehab) <= 10),
        ("≥ 5× faster than OneshotPlanner on every problem", f"min {slowest}×", slowest >= 5),
        ("event → corrective command p50 ≤ 30 ms", f"{reaction:.1f} ms", reaction <= 30),
        (f"compile {largest['states']} states < 5 s", f"{largest['median_s']:.2f} s", largest["median_s"] < 5),
    ]


if __name__ == "__main__":
    sys.exit(main())
