"""The warm planning path: every plan it gives validates for the state, and it falls back when it must.

These tests check correctness only; how fast the path is lives in bench/.
"""

from __future__ import annotations

import pytest

from pelea_py.fast_planning import WarmFastDownward, state_key
from pelea_py.planning import (
    CLASSICAL_ENGINE,
    NUMERIC_ENGINE,
    is_valid,
    plan_from_steps,
)
from pelea_py.replanner import LIBRARY_ENGINE, WARM_ENGINE, Replanner
from pelea_py.usecase import UseCaseInfo, interrupt_nominal_flow
from tests.conftest import IPC


def _valid_for(replanner: Replanner, state, steps) -> bool:
    problem = replanner.task.problem_from(state)
    return is_valid(problem, plan_from_steps(problem, steps))


@pytest.fixture(scope="module")
def rehab(compiled_dir):
    out = compiled_dir("rehabilitation", "numeric")
    replanner = Replanner(out / "domain.pddl", out / "problem.pddl", UseCaseInfo.load(out / "usecase.yaml"))
    yield replanner
    replanner.close()


def _after(replanner: Replanner, steps, count: int):
    state = replanner.task.initial_state()
    for name, args in steps[:count]:
        state = replanner.task.apply(state, name, args)
    return state


def test_recovery_plans_are_ready_ahead_and_valid_for_the_actual_state(rehab):
    first = rehab.plan(rehab.task.initial_state())
    assert first.engine == NUMERIC_ENGINE
    assert rehab.wait_until_anticipated()
    state = _after(rehab, first.steps, 9)  # in the exercise loop of island 2
    event = interrupt_nominal_flow(rehab.info.apply_event(state, "patient-left", ["p1"]))
    recovery = rehab.plan(event)
    assert recovery.engine == LIBRARY_ENGINE
    assert [name for name, _ in recovery.steps][:3] == ["search-patient", "restore-island-2", "execute-pose"]
    assert _valid_for(rehab, event, recovery.steps)


def test_a_recovery_planned_ahead_that_does_not_fit_its_state_is_dropped_when_checked_ahead(rehab):
    first = rehab.plan(rehab.task.initial_state())
    assert rehab.wait_until_anticipated()
    state = _after(rehab, first.steps, 6)
    event = interrupt_nominal_flow(rehab.info.apply_event(state, "patient-left", ["p1"]))
    bogus = (("finish-exercise", ("nao", "p1", "s1", "e1")),)
    rehab.library.clear()
    rehab.library.add_entries([(event, bogus)])  # as if the helper had sent a wrong plan
    assert rehab.check_ahead(budget=5.0) == 1
    assert len(rehab.library) == 0
    recovery = rehab.plan(event)
    assert recovery.engine == NUMERIC_ENGINE and _valid_for(rehab, event, recovery.steps)


def test_a_failed_action_replans_from_the_plan_suffix(rehab):
    first = rehab.plan(rehab.task.initial_state())
    rehab.flush()
    state = _after(rehab, first.steps, 4)
    again = rehab.plan(state)
    assert again.engine == LIBRARY_ENGINE and again.steps == first.steps[4:]


def test_a_stored_plan_that_does_not_fit_the_state_is_not_used(rehab):
    state = _after(rehab, rehab.plan(rehab.task.initial_state()).steps, 2)
    rehab.flush()
    rehab.library._plans[state_key(state)] = (("finish-exercise", ("nao", "p1", "s1", "e1")),)  # tampered
    outcome = rehab.plan(state)
    assert outcome.engine == NUMERIC_ENGINE  # fell back to the planner
    assert _valid_for(rehab, state, outcome.steps)


@pytest.fixture(scope="module")
def logistics():
    replanner = Replanner(IPC / "logistics00" / "domain.pddl", IPC / "logistics00" / "probLOGISTICS-5-1.pddl",
                          UseCaseInfo.plain("logistics"))
    yield replanner
    replanner.close()


def test_warm_fast_downward_plans_from_a_perturbed_state(logistics):
    first = logistics.plan(logistics.task.initial_state())
    logistics.flush()
    assert first.engine == WARM_ENGINE  # even the first plan: the translation was done at start
    state = _after(logistics, first.steps, 5)
    # someone moved a truck: a state the library has never seen
    truck_at = next(f for f in state.facts if f[0] == "at" and f[1].startswith("tru"))
    other = next(f[1] for f in state.facts if f[0] == "in-city" and f[2] == next(
        c[2] for c in state.facts if c[0] == "in-city" and c[1] == truck_at[2]) and f[1] != truck_at[2])
    moved = state.with_changes(add=[("at", truck_at[1], other)], delete=[truck_at])
    outcome = logistics.plan(moved)
    assert outcome.engine == WARM_ENGINE
    assert _valid_for(logistics, moved, outcome.steps)


def test_warm_fast_downward_declines_a_state_its_translation_cannot_express(logistics):
    warm = logistics.warm_fd
    state = logistics.task.initial_state()
    package = next(f for f in state.facts if f[0] == "package")
    not_a_package = state.with_changes(delete=[package])  # a fact the translator folded into a constant
    assert warm.initial_values(not_a_package) is None
    outcome = logistics.plan(not_a_package)
    assert outcome.engine == CLASSICAL_ENGINE  # the plain call served
    if outcome.steps is not None:
        assert _valid_for(logistics, not_a_package, outcome.steps)


def test_warm_fast_downward_declines_an_event_fact_it_never_translated(compiled_dir):
    out = compiled_dir("rehabilitation", "classical")
    replanner = Replanner(out / "domain.pddl", out / "problem.pddl", UseCaseInfo.load(out / "usecase.yaml"),
                          anticipate=False)
    state = replanner.task.initial_state()
    event = interrupt_nominal_flow(replanner.info.apply_event(state, "patient-left", ["p1"]))
    assert isinstance(replanner.warm_fd, WarmFastDownward)
    assert replanner.warm_fd.initial_values(event) is None  # (patient-left p1) is unreachable in the translation
    outcome = replanner.plan(event)
    assert outcome.engine == CLASSICAL_ENGINE and _valid_for(replanner, event, outcome.steps)


def test_without_the_warm_path_every_plan_comes_from_the_planner(compiled_dir):
    out = compiled_dir("blocksworld", "classical")
    replanner = Replanner(out / "domain.pddl", out / "problem.pddl", UseCaseInfo.plain("blocks"), warm=False)
    state = replanner.task.initial_state()
    assert replanner.plan(state).engine == CLASSICAL_ENGINE
    replanner.flush()
    assert replanner.plan(state).engine == CLASSICAL_ENGINE


def test_a_planner_that_fails_is_reported_and_another_engine_answers(compiled_dir):
    out = compiled_dir("blocksworld", "classical")
    replanner = Replanner(out / "domain.pddl", out / "problem.pddl", UseCaseInfo.plain("blocks"),
                          engine="no-such-planner", warm=False)
    assert replanner.engine_chain() == ["no-such-planner", CLASSICAL_ENGINE]
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.engine == CLASSICAL_ENGINE
    assert "no-such-planner failed" in outcome.status
    assert _valid_for(replanner, replanner.task.initial_state(), outcome.steps)


def test_an_unsolvable_problem_is_a_definite_no_plan(tmp_path):
    replanner = Replanner(IPC / "gripper" / "domain.pddl", IPC.parent / "unreachable-gripper.pddl",
                          UseCaseInfo.plain("gripper"), warm=False)
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.steps is None and "unsolvable" in outcome.status
