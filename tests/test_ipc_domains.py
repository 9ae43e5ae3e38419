"""The generated logistics and blocksworld domains solve IPC problems as they are published.

Each plan found with the generated domain is then checked, by unified-planning's
validator, against the original IPC domain file: the model reproduces the benchmark.
"""

from __future__ import annotations

import pytest

from pelea_py.core.pddl_input import load_task
from pelea_py.core.task import Task
from pelea_py.planners.up_engines import is_valid, plan_from_steps, solve
from tests.conftest import IPC

LOGISTICS = [f"probLOGISTICS-{n}-{k}.pddl" for n in (4, 5, 6) for k in (0, 1, 2)]
BLOCKS = [f"probBLOCKS-{n}-{k}.pddl" for n in (4, 5, 6, 7, 8) for k in (0, 1, 2)]


def _check(compiled_dir, scenario: str, ipc_folder: str, problem_file: str) -> None:
    generated = compiled_dir(scenario, "classical") / "domain.pddl"
    problem = IPC / ipc_folder / problem_file
    outcome = solve(Task.from_files(generated, problem).problem)
    assert outcome.solved, outcome.status
    original = load_task(IPC / ipc_folder / "domain.pddl", problem).problem
    assert is_valid(original, plan_from_steps(original, outcome.steps))


@pytest.mark.parametrize("problem_file", LOGISTICS)
def test_generated_logistics_solves_ipc_problem(compiled_dir, problem_file):
    _check(compiled_dir, "logistics", "logistics00", problem_file)


@pytest.mark.parametrize("problem_file", BLOCKS)
def test_generated_blocksworld_solves_ipc_problem(compiled_dir, problem_file):
    _check(compiled_dir, "blocksworld", "blocks", problem_file)


def test_a_plan_that_breaks_the_original_domain_is_rejected(compiled_dir):
    """The cross-check can fail: dropping a step makes the plan invalid in the IPC domain."""
    problem = IPC / "blocks" / "probBLOCKS-4-0.pddl"
    outcome = solve(Task.from_files(compiled_dir("blocksworld", "classical") / "domain.pddl", problem).problem)
    original = load_task(IPC / "blocks" / "domain.pddl", problem).problem
    assert not is_valid(original, plan_from_steps(original, outcome.steps[1:]))
