"""Compile time against model size: synthetic chains of N states, islands of ten states, one event."""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from compiler import compile_file

SIZES = (10, 100, 1000, 10000)


def synthetic_model(states: int) -> str:
    """A nominal flow s0 -> s1 -> ... with an island every ten states and a patient-left event."""
    lines = ['<?xml version="1.0"?>', f'<use-case name="synthetic-{states}" format="1">',
             '<types><type name="robot"/><type name="person"/></types>', "<predicates>"]
    for i in range(states):
        lines.append(f'<predicate name="done-{i}" kind="internal"><param name="r" type="robot"/>'
                     '<param name="p" type="person"/></predicate>')
    lines += ['<predicate name="gone" kind="sensed"><param name="p" type="person"/></predicate>',
              "</predicates>", '<workflow start="s0">', '<state id="s0"/>']
    for i in range(states - 1):
        lines.append(f'<action name="step-{i}" from="s{i}" to="s{i + 1}"><add predicate="done-{i}" args="?r ?p"/></action>')
        if i % 10 == 0:  # the action into an island belongs to the phase before it
            if i:
                lines.append("</island>")
            lines.append(f'<island name="phase-{i // 10}" restoration-point="s{i + 1}">')
        lines.append(f'<state id="s{i + 1}"><fact predicate="done-{i}" args="?r ?p"/></state>')
    lines += ["</island>" if states > 1 else "", "</workflow>",
              '<events><event name="left"><param name="p" type="person"/><unexpected><add predicate="gone" args="?p"/>'
              '</unexpected><corrective-action name="call"><delete predicate="gone" args="?p"/></corrective-action>'
              "</event></events>",
              '<problems><problem name="one"><objects><object name="r1" type="robot"/><object name="p1" type="person"/>'
              f'</objects><init/><goal><fact predicate="done-{states - 2}" args="r1 p1"/></goal></problem></problems>',
              "</use-case>"]
    return "\n".join(lines)


def run(repetitions: int = 3, echo=print) -> list[dict]:
    results = []
    with tempfile.TemporaryDirectory(prefix="pelea-bench-") as tmp:
        for states in SIZES:
            path = Path(tmp) / f"model-{states}.xml"
            path.write_text(synthetic_model(states))
            samples = []
            for _ in range(repetitions):
                started = time.perf_counter()
                compiled = compile_file(path)
                samples.append(time.perf_counter() - started)
            seconds = statistics.median(samples)
            results.append({"states": states, "median_s": round(seconds, 4),
                            "us_per_state": round(seconds / states * 1e6, 1),
                            "domain_bytes": len(compiled.domain)})
            echo(f"compile {states:6} states: {seconds:8.4f} s ({results[-1]['us_per_state']} us/state)")
    return results
