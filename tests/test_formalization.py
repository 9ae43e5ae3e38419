"""Formalization details beyond the rehabilitation figures: while-loops, sensed-only islands,
enabling facts, recovery before any island, and the blocks game's turn-taking."""

from __future__ import annotations

from pathlib import Path

import pddl
import pytest

from compiler import compile_file
from compiler.output import write_outputs
from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.up_engines import solve

MODELS = Path(__file__).resolve().parent / "models"


@pytest.fixture(params=["numeric", "classical"])
def waiting(request, tmp_path):
    out = tmp_path / request.param
    write_outputs(out, compile_file(MODELS / "waiting.xml", target=request.param).files)
    return out


def _action(folder: Path, name: str):
    return next(a for a in pddl.parse_domain(folder / "domain.pddl").actions if a.name == name)


def test_while_loop_runs_its_body_until_the_sensed_fact_holds(waiting):
    assert "(not (child-ready ?c))" in str(_action(waiting, "encourage").precondition)
    start = str(_action(waiting, "start-game").precondition)
    assert "(child-ready ?c)" in start and "(not (child-ready" not in start


def test_an_island_of_sensed_facts_gets_a_restorer_without_delete_effects(waiting):
    effect = str(_action(waiting, "restore-island-1").effect)
    assert "(restore)" in effect
    assert "encouraged" not in effect and "playing" not in effect


def test_a_negated_state_fact_declares_negative_preconditions(waiting):
    assert ":negative-preconditions" in (waiting / "domain.pddl").read_text()


@pytest.mark.parametrize(("steps_before", "expected"), [
    (0, ["call-child", "resume-nominal-flow", "start-game"]),
    (1, ["call-child", "restore-island-1", "start-game"]),
])
def test_an_event_before_and_inside_the_island_is_recovered(waiting, steps_before, expected):
    task = Task.from_files(waiting / "domain.pddl", waiting / "problem.pddl")
    state = task.initial_state()
    if steps_before:
        state = _enter_island(task, state)
    state = UseCaseInfo.load(waiting / "usecase.yaml").apply_event(state, "child-distracted", ["ana"])
    outcome = solve(task.problem_from(interrupt_nominal_flow(state)))
    assert [name for name, _ in outcome.steps] == expected


def _enter_island(task: Task, state):
    """Make the child not ready yet, so that the robot encourages her once (entering island 1)."""
    state = state.with_changes(delete=[("child-ready", "ana")])
    state = task.apply(state, "encourage", ["ana"])
    assert state is not None
    return state.with_changes(add=[("child-ready", "ana")])


def test_blocks_game_actions_require_play_time_and_finish_exercise_ends_it(compiled_dir):
    out = compiled_dir("blocks-game", "numeric")
    assert "(play-time)" in str(_action(out, "pick-up").precondition)
    assert "(play-time)" in str(_action(out, "change-player").precondition)
    assert "(not (play-time))" in str(_action(out, "finish-exercise").effect)
    assert "play-time" not in str(_action(out, "start-game").precondition)


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_blocks_game_plan_alternates_child_and_robot(compiled_dir, target):
    out = compiled_dir("blocks-game", target)
    outcome = solve(Task.from_files(out / "domain.pddl", out / "problem.pddl").problem)
    assert outcome.solved
    movers = [args[-1] for name, args in outcome.steps if name in ("put-down", "stack")]
    assert len(movers) >= 3
    assert all(a != b for a, b in zip(movers, movers[1:]))
    assert outcome.steps[-1].name == "finish-exercise"


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_a_counter_per_object_starts_at_0_for_each_object_the_problem_leaves_unset(tmp_path, target):
    """(waves ?p): no problem gives its start, each person's count starts at 0 and the loop runs
    ann's two rounds (without those values the robot and monitoring could not simulate the task)."""
    out = tmp_path / target
    write_outputs(out, compile_file(MODELS / "counted-per-person.xml", target=target).files)
    task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
    outcome = solve(task.problem_from(task.initial_state()))
    assert [name for name, _ in outcome.steps] == ["look", "wave", "wave", "finish"]


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_an_action_that_changes_nothing_leaves_the_task_solvable_by_every_engine(tmp_path, target):
    """A step back to a state whose facts already hold compiles to an action without effects; UP
    writes it with no :effect, which Fast Downward refused (an internal error read as no plan)."""
    out = tmp_path / target
    write_outputs(out, compile_file(MODELS / "step-back.xml", target=target).files)
    task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
    assert not task.problem.action("look-again").effects
    engines = ["fast-downward"] if target == "classical" else ["enhsp-opt", "enhsp"]
    for engine in engines:
        outcome = solve(task.problem, engine=engine)
        assert outcome.solved, (engine, outcome.status)
        assert "look-again" not in [name for name, _ in outcome.steps]
