"""The rehabilitation use case solves, walks its islands in order, and recovers at the PDDL level."""

from __future__ import annotations

import pytest

from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.up_engines import CLASSICAL_ENGINE, NUMERIC_ENGINE, solve

POSE_NUMBER = 3  # the value the shipped problem gives (pose-number e1)
ISLAND_1 = ["greet-patient", "go-to-training-area", "start-training"]
LOOP = ["execute-pose", "correct-pose", "finish-pose"]


def _task(compiled_dir, target: str) -> Task:
    out = compiled_dir("rehabilitation", target)
    return Task.from_files(out / "domain.pddl", out / "problem.pddl")


def _info(compiled_dir, target: str) -> UseCaseInfo:
    return UseCaseInfo.load(compiled_dir("rehabilitation", target) / "usecase.yaml")


@pytest.mark.parametrize(("target", "engine"), [("numeric", NUMERIC_ENGINE), ("classical", CLASSICAL_ENGINE)])
def test_nominal_plan_walks_island_1_then_island_2_with_pose_number_iterations(compiled_dir, target, engine):
    task = _task(compiled_dir, target)
    outcome = solve(task.problem)
    assert outcome.engine == engine
    assert outcome.solved, outcome.status
    names = [name for name, _ in outcome.steps]
    assert names == ["detect-patient", "identify-patient", *ISLAND_1, *LOOP * POSE_NUMBER, "finish-exercise"]


def _state_after(task: Task, steps, count: int):
    state = task.initial_state()
    for name, args in steps[:count]:
        state = task.apply(state, name, args)
        assert state is not None, f"{name} not applicable"
    return state


@pytest.mark.parametrize("target", ["numeric", "classical"])
@pytest.mark.parametrize(
    ("island", "executed", "restoration_action"),
    [
        (1, 3, "greet-patient"),  # after greet-patient, before going to the training area
        (2, 9, "execute-pose"),  # in the second pose of the exercise loop
    ],
)
def test_patient_left_recovers_through_corrective_restorer_and_restoration_point(
    compiled_dir, target, island, executed, restoration_action
):
    task = _task(compiled_dir, target)
    nominal = solve(task.problem)
    state = _state_after(task, nominal.steps, executed)
    state = interrupt_nominal_flow(_info(compiled_dir, target).apply_event(state, "patient-left", ["p1"]))
    assert ("patient-left", "p1") in state.facts
    assert ("can-continue",) not in state.facts

    recovery = solve(task.problem_from(state))

    assert recovery.solved, recovery.status
    names = [name for name, _ in recovery.steps]
    assert names[:3] == ["search-patient", f"restore-island-{island}", restoration_action]
    final = _state_after(task.__class__(task.problem_from(state)), recovery.steps, len(recovery.steps))
    assert task.goals_hold(final)
    assert names.count("finish-pose") == POSE_NUMBER  # the exercise restarts from its first pose


def test_without_the_event_the_nominal_flow_cannot_be_resumed_by_a_restorer(compiled_dir):
    """A restorer needs (restore-action): only a corrective action makes it applicable."""
    task = _task(compiled_dir, "numeric")
    state = interrupt_nominal_flow(task.initial_state())
    assert not task.applicable(state, "restore-island-1", [])
    assert not task.applicable(state, "detect-patient", ["nao", "p1"])


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_a_persistent_counter_keeps_the_rounds_done_across_a_restore(tmp_path, target):
    """The modelling choice docs/model-format.md shows: persistent="true" on the counter keeps finished poses."""
    from compiler import compile_file
    from compiler.output import write_outputs
    from tests.conftest import model_path

    text = model_path("rehabilitation").read_text().replace(
        '<function name="pose-counter" kind="internal"/>', '<function name="pose-counter" kind="internal" persistent="true"/>')
    (tmp_path / "model.xml").write_text(text)
    write_outputs(tmp_path / "out", compile_file(tmp_path / "model.xml", target=target).files)
    task = Task.from_files(tmp_path / "out" / "domain.pddl", tmp_path / "out" / "problem.pddl")
    info = UseCaseInfo.load(tmp_path / "out" / "usecase.yaml")
    nominal = solve(task.problem)
    state = _state_after(task, nominal.steps, 10)  # the first pose finished, the second shown and corrected
    state = interrupt_nominal_flow(info.apply_event(state, "patient-left", ["p1"]))

    recovery = solve(task.problem_from(state))

    names = [name for name, _ in recovery.steps]
    assert names[:2] == ["search-patient", "restore-island-2"]
    assert names.count("finish-pose") == POSE_NUMBER - 1  # the finished pose is not done again
    final = _state_after(task.__class__(task.problem_from(state)), recovery.steps, len(recovery.steps))
    assert task.goals_hold(final)
