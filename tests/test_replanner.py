"""Decision support's planning, without DDS: Kairos in-process for every request, every plan valid.

Each plan Kairos gives is checked here by unified-planning's own validator (an independent
implementation of the semantics); the plan lengths are compared with enhsp-opt's optimal ones
on the rehabilitation use case; what Kairos declines goes to the UP planners.
"""

from __future__ import annotations

import random

import pytest

from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.chain import PlannerChain
from pelea_py.planners.kairos import IN_PROCESS
from pelea_py.planners.up_engines import CLASSICAL_ENGINE, NUMERIC_ENGINE, is_valid, plan_from_steps, solve
from pelea_py.ports.planner import PlanOutcome
from tests.conftest import IPC


def _valid(replanner: PlannerChain, state, steps) -> bool:
    problem = replanner.task.problem_from(state)
    return is_valid(problem, plan_from_steps(problem, steps))


def _states_along(replanner: PlannerChain, steps):
    state = replanner.task.initial_state()
    yield state
    for name, args in steps:
        state = replanner.task.apply(state, name, args)
        yield state


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_every_rehabilitation_request_is_planned_in_process_and_valid(compiled_dir, target):
    out = compiled_dir("rehabilitation", target)
    info = UseCaseInfo.load(out / "usecase.yaml")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
    nominal = replanner.plan(replanner.task.initial_state())
    assert nominal.engine == IN_PROCESS and len(nominal.steps) == 15
    for done, state in enumerate(list(_states_along(replanner, nominal.steps))[:-1]):
        rest = replanner.plan(state)
        assert rest.engine == IN_PROCESS and _valid(replanner, state, rest.steps)
        assert len(rest.steps) == 15 - done  # as short as the rest of the (optimal) nominal plan
        event = interrupt_nominal_flow(info.apply_event(state, "patient-left", ["p1"]))
        recovery = replanner.plan(event)
        assert recovery.engine == IN_PROCESS, recovery.status
        assert _valid(replanner, event, recovery.steps)
        assert [n for n, _ in recovery.steps].count("greet-patient") <= 1  # never a stray second greeting


@pytest.mark.parametrize(("target", "optimal"), [("numeric", NUMERIC_ENGINE), ("classical", CLASSICAL_ENGINE)])
@pytest.mark.parametrize("executed", [3, 9])  # island 1, island 2
def test_a_recovery_is_no_longer_than_the_optimal_plan(compiled_dir, target, optimal, executed):
    out = compiled_dir("rehabilitation", target)
    info = UseCaseInfo.load(out / "usecase.yaml")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
    nominal = replanner.plan(replanner.task.initial_state())
    state = list(_states_along(replanner, nominal.steps))[executed]
    event = interrupt_nominal_flow(info.apply_event(state, "patient-left", ["p1"]))
    ours = replanner.plan(event)
    reference = solve(replanner.task.problem_from(event), engine=NUMERIC_ENGINE if target == "numeric" else optimal)
    assert ours.engine == IN_PROCESS and reference.solved
    assert len(ours.steps) <= len(reference.steps)


@pytest.mark.parametrize("pair", [
    ("logistics00/domain.pddl", "logistics00/probLOGISTICS-6-2.pddl"),  # (in ?obj ?obj): repaired for Kairos too
    ("blocks/domain.pddl", "blocks/probBLOCKS-8-0.pddl"),
    ("gripper/domain.pddl", "gripper/prob02.pddl"),
])
def test_ipc_tasks_and_perturbed_states_are_planned_in_process_and_valid(pair):
    replanner = PlannerChain(IPC / pair[0], IPC / pair[1])
    assert replanner.in_process is not None
    nominal = replanner.plan(replanner.task.initial_state())
    assert nominal.engine == IN_PROCESS and _valid(replanner, replanner.task.initial_state(), nominal.steps)
    states = list(_states_along(replanner, nominal.steps))
    for seed in range(3):  # a step done out of turn: a state the plan never passes through
        at = random.Random(seed).randrange(len(nominal.steps) // 2)
        ahead = [s for s in nominal.steps[at + 1:] if replanner.task.applicable(states[at], *s)]
        if not ahead:
            continue
        state = replanner.task.apply(states[at], *random.Random(seed).choice(ahead))
        outcome = replanner.plan(state)
        assert outcome.engine == IN_PROCESS and _valid(replanner, state, outcome.steps)


def test_what_kairos_declines_goes_to_the_unified_planning_planners(compiled_dir, monkeypatch):
    out = compiled_dir("blocksworld", "classical")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
    assert replanner.engine_chain() == [IN_PROCESS, CLASSICAL_ENGINE]

    def declined(state):
        return PlanOutcome(None, IN_PROCESS, 0.0, "timeout")

    monkeypatch.setattr(replanner.in_process, "plan", declined)
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.engine == CLASSICAL_ENGINE and "kairos: timeout" in outcome.status
    assert _valid(replanner, replanner.task.initial_state(), outcome.steps)


def test_a_plan_the_validator_refuses_is_never_answered_and_the_next_engine_serves(compiled_dir, monkeypatch):
    out = compiled_dir("blocksworld", "classical")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
    checked = []

    def refuse(problem_text, plan):
        checked.append(len(plan.steps))
        return False

    monkeypatch.setattr(replanner.in_process, "valid", refuse)
    outcome = replanner.plan(replanner.task.initial_state())
    assert checked and outcome.engine == CLASSICAL_ENGINE and "kairos: invalid_plan" in outcome.status
    assert _valid(replanner, replanner.task.initial_state(), outcome.steps)


def test_a_search_is_kept_until_released_and_the_next_plan_releases_the_last(compiled_dir):
    out = compiled_dir("blocksworld", "classical")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl")
    first = replanner.plan(replanner.task.initial_state())
    assert first.engine == IN_PROCESS and len(replanner.in_process.finished) == 1  # its state space still held
    replanner.plan(replanner.task.initial_state())
    assert len(replanner.in_process.finished) == 1  # the first search was destroyed before the second began
    replanner.release()  # decision support, once its answer is out
    assert replanner.in_process.finished == []


def test_a_planner_that_fails_is_reported_and_another_engine_answers(compiled_dir):
    out = compiled_dir("blocksworld", "classical")
    replanner = PlannerChain(out / "domain.pddl", out / "problem.pddl", engine="no-such-planner")
    assert replanner.engine_chain() == ["no-such-planner", CLASSICAL_ENGINE] and replanner.in_process is None
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.engine == CLASSICAL_ENGINE
    assert "no-such-planner: unknown planner (unified-planning's: fast-downward," in outcome.status  # not an empty reason
    assert _valid(replanner, replanner.task.initial_state(), outcome.steps)


def test_an_unsolvable_problem_is_a_definite_no_plan():
    replanner = PlannerChain(IPC / "gripper" / "domain.pddl", IPC.parent / "unreachable-gripper.pddl")
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.steps is None and outcome.status == "unsolvable_proven" and outcome.engine == IN_PROCESS
    # the search's states are not the boxes a use case draws: said as situations, counted plainly
    assert outcome.why == "the planner searched every situation reachable from the start, and none satisfies the goal"


def test_a_goal_no_action_can_reach_is_named_with_why(tmp_path):
    """No plan, and the user is told which goal can never hold and what it would need."""
    (tmp_path / "domain.pddl").write_text("""(define (domain chores) (:requirements :strips :typing) (:types job)
  (:predicates (done ?j - job) (ready))
  (:action do :parameters (?j - job) :precondition (ready) :effect (done ?j)))""")
    (tmp_path / "problem.pddl").write_text("""(define (problem p) (:domain chores) (:objects a b - job)
  (:init (done a)) (:goal (and (done a) (done b))))""")
    replanner = PlannerChain(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.status == "unsolvable_proven"
    assert "(done b) can never be reached" in outcome.why and "(ready)" in outcome.why


def test_why_there_is_no_plan_follows_the_first_reason_and_names_the_other_goals(tmp_path):
    """A greeting that needs what only comes after it (a circle), a restorer that never runs, a second
    goal: one line follows the first reason down and names the rest, without types or Kairos' heading."""
    (tmp_path / "domain.pddl").write_text("""(define (domain visit) (:requirements :strips :typing) (:types robot person)
  (:predicates (greeted ?r - robot ?p - person) (offered ?r - robot ?p - person) (done ?p - person)
               (restore-action) (left ?p - person))
  (:action greet :parameters (?r - robot ?p - person) :precondition (offered ?r ?p) :effect (greeted ?r ?p))
  (:action offer :parameters (?r - robot ?p - person) :precondition (greeted ?r ?p) :effect (offered ?r ?p))
  (:action restore :parameters (?r - robot ?p - person) :precondition (restore-action) :effect (offered ?r ?p))
  (:action finish :parameters (?r - robot ?p - person) :precondition (offered ?r ?p) :effect (done ?p)))""")
    (tmp_path / "problem.pddl").write_text("""(define (problem p) (:domain visit) (:objects nao - robot ann - person)
  (:init) (:goal (and (done ann) (left ann))))""")
    replanner = PlannerChain(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    why = replanner.plan(replanner.task.initial_state()).why
    assert "atoms" not in why and " - robot" not in why
    assert why.count("restore") <= 1  # the restorer's branch is not followed
    assert "(a circle: each needs the other first)" in why
    assert why.startswith("(done ann) can never be reached") or why.startswith("(left ann) can never be reached")
    assert "nor can (left ann)" in why or "nor can (done ann)" in why


def test_a_comment_that_mentions_init_does_not_move_the_rewritten_state(tmp_path, compiled_dir):
    out = compiled_dir("rehabilitation")
    problem = tmp_path / "problem.pddl"
    problem.write_text("; the robot's (:init is sensed, see below\n" + (out / "problem.pddl").read_text())
    replanner = PlannerChain(out / "domain.pddl", problem)
    assert replanner.in_process is not None
    outcome = replanner.plan(replanner.task.initial_state())
    assert outcome.engine == IN_PROCESS and len(outcome.steps) == 15
