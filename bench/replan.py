"""Replan latency, state in -> plan out: decision support's planner against a cold OneshotPlanner call.

Both are measured in the same run, on the same states, each call cold (nothing
is kept between requests but the parsed domain). Rehabilitation states are the
paper's case (the patient leaves in island 1 or island 2). Blocks-game and IPC
states are mid-plan states perturbed by a later plan step done out of turn. The
plan lengths are reported beside the reference planner's (enhsp-opt for the
numeric rehabilitation, Fast Downward for the rest).
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from pathlib import Path

from compiler import compile_file
from compiler.output import write_outputs
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.chain import PlannerChain
from pelea_py.planners.up_engines import solve

ROOT = Path(__file__).resolve().parents[1]
IPC = ROOT / "tests" / "fixtures" / "ipc"
LOGISTICS = ["4-0", "6-2", "8-0", "10-0", "12-0"]
BLOCKS = ["4-0", "6-0", "8-0", "10-0", "12-0"]


def summary(samples: list[float]) -> dict:
    ordered = sorted(samples)
    return {
        "n": len(samples),
        "median_ms": round(statistics.median(ordered) * 1000, 3),
        "p90_ms": round(ordered[min(len(ordered) - 1, int(0.9 * len(ordered)))] * 1000, 3),
        "max_ms": round(ordered[-1] * 1000, 3),
    }


def _time(function, repetitions: int, then=lambda: None) -> tuple[list[float], object]:
    """``function``'s times; ``then`` runs after each call, untimed (what a node does once its answer is out)."""
    samples, result = [], None
    for _ in range(repetitions):
        started = time.perf_counter()
        result = function()
        samples.append(time.perf_counter() - started)
        then()
    return samples, result


def _compiled(name: str, target: str, folder: Path) -> Path:
    out = folder / f"{name}-{target}"
    write_outputs(out, compile_file(ROOT / "scenarios" / name / "model.xml", target=target).files)
    return out


def _after(replanner: PlannerChain, steps, count: int):
    state = replanner.task.initial_state()
    for name, args in steps[:count]:
        state = replanner.task.apply(state, name, args)
    return state


def _perturbed(replanner: PlannerChain, steps, seed: int):
    """Half-way through the plan, a later step happens out of turn (someone else did it): a state
    the plan never passes through. Without such a step, the half-way state itself."""
    half = len(steps) // 2
    state = _after(replanner, steps, half)
    ahead = [step for step in steps[half + 1 :] if step != steps[half] and replanner.task.applicable(state, *step)]
    if not ahead:
        return state
    return replanner.task.apply(state, *random.Random(seed).choice(ahead))


def _block_fell(replanner: PlannerChain, steps):
    """The paper's section-6 example: a held block falls on the table (sensed; no restorer helps)."""
    state = replanner.task.initial_state()
    for name, args in steps[: len(steps) // 2]:
        state = replanner.task.apply(state, name, args)
    for index in range(len(steps) // 2, len(steps)):
        held = next((f for f in state.facts if f[0] == "holding-by"), None)
        if held:
            block, player = held[1], held[2]
            return state.with_changes(add=[("on-table", block), ("clear", block), ("arm-empty", player)], delete=[held])
        state = replanner.task.apply(state, *steps[index])
    raise AssertionError("nobody holds a block in this plan")


def _case(label: str, replanner: PlannerChain, state, repetitions: int) -> dict:
    # Decision support frees the search once the plan is published (PlannerChain.release): as it does.
    replanner.release()  # the nominal plan's search, not to be freed inside the first timed call
    fast_samples, fast = _time(lambda: replanner.plan(state), repetitions, then=replanner.release)
    problem = replanner.task.problem_from(state)
    plain_samples, plain = _time(lambda: solve(problem), max(3, repetitions // 4))
    fast_summary, plain_summary = summary(fast_samples), summary(plain_samples)
    return {
        "case": label,
        "fast_path": {**fast_summary, "served_by": fast.engine, "plan_length": len(fast.steps or ())},
        "oneshot": {**plain_summary, "engine": plain.engine, "plan_length": len(plain.steps or ())},
        "speedup_median": round(plain_summary["median_ms"] / fast_summary["median_ms"], 1),
    }


def run(repetitions: int = 20, echo=print) -> list[dict]:
    results = []
    with tempfile.TemporaryDirectory(prefix="pelea-bench-") as tmp:
        folder = Path(tmp)
        for target in ("numeric", "classical"):
            out = _compiled("rehabilitation", target, folder)
            info = UseCaseInfo.load(out / "usecase.yaml")
            replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
            nominal = replanner.plan(replanner.task.initial_state())
            for island, executed in ((1, 3), (2, 9)):
                state = interrupt_nominal_flow(info.apply_event(_after(replanner, nominal.steps, executed),
                                                                "patient-left", ["p1"]))
                results.append(_case(f"rehabilitation {target}, patient left in island {island}", replanner, state,
                                     repetitions))
                echo(_line(results[-1]))
        out = _compiled("blocks-game", "classical", folder)
        pairs = [("blocks-game (a held block fell)", out / "domain.pddl", out / "problem.pddl")]
        pairs += [(f"IPC logistics {p} (perturbed)", IPC / "logistics00" / "domain.pddl",
                   IPC / "logistics00" / f"probLOGISTICS-{p}.pddl") for p in LOGISTICS]
        pairs += [(f"IPC blocks {p} (perturbed)", IPC / "blocks" / "domain.pddl", IPC / "blocks" / f"probBLOCKS-{p}.pddl")
                  for p in BLOCKS]
        for seed, (label, domain, problem) in enumerate(pairs):
            replanner = PlannerChain(domain, problem)
            nominal = replanner.plan(replanner.task.initial_state())
            fell = label.startswith("blocks-game")
            state = _block_fell(replanner, nominal.steps) if fell else _perturbed(replanner, nominal.steps, seed)
            results.append(_case(label, replanner, state, repetitions))
            echo(_line(results[-1]))
    return results


def _line(result: dict) -> str:
    fast, plain = result["fast_path"], result["oneshot"]
    return (f"{result['case']:52} {fast['served_by']} {fast['median_ms']:8.2f} ms (p90 {fast['p90_ms']:8.2f}, "
            f"{fast['plan_length']} steps) | {plain['engine']} {plain['median_ms']:8.2f} ms ({plain['plan_length']} "
            f"steps) | x{result['speedup_median']}")
