"""Shared fixtures: the shipped scenarios, IPC benchmark files and compiled outputs."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler import compile_file
from compiler.output import write_outputs

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
IPC = Path(__file__).resolve().parent / "fixtures" / "ipc"
SCENARIO_NAMES = sorted(p.name for p in SCENARIOS.iterdir() if (p / "model.xml").is_file())


def model_path(name: str) -> Path:
    return SCENARIOS / name / "model.xml"


@pytest.fixture(scope="session")
def compiled_dir(tmp_path_factory):
    """Compile a shipped scenario for a target once per session; returns its output folder."""
    cache: dict[tuple[str, str], Path] = {}

    def build(name: str, target: str = "numeric") -> Path:
        if (name, target) not in cache:
            out = tmp_path_factory.mktemp(f"{name}-{target}")
            write_outputs(out, compile_file(model_path(name), target=target).files)
            cache[name, target] = out
        return cache[name, target]

    return build


@pytest.fixture()
def run(tmp_path):
    """Start ``pelea run ARGS`` sessions (real processes, a private domain); stopped after the test."""
    from tests.system import Session

    sessions: list[Session] = []

    def start(*args: str) -> Session:
        session = Session(tmp_path / f"s{len(sessions)}", list(args))
        sessions.append(session)
        return session

    yield start
    for session in sessions:
        session.close()
