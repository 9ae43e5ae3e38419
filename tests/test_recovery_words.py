"""Each event's recovery told in the therapist's words, from a compiled model's own use case: what the
robot does first, how the interrupted island goes on (starts again, or goes on keeping what is
persistent), the next step; the planner's names (restore-island-k, resume-nominal-flow) never in it."""

from __future__ import annotations

import pytest

from compiler import compile_file
from pelea_py.app.preflight import SCENARIOS
from pelea_py.core.recovery_words import bookkeeping_in_words, told_recovery
from pelea_py.core.usecase import UseCaseInfo


def _info(scenario: str) -> UseCaseInfo:
    return UseCaseInfo.parse(compile_file(SCENARIOS / scenario / "model.xml").files["usecase.yaml"])


def test_an_island_that_restarts_is_told_starting_again_at_its_restoration_point():
    info = _info("rehabilitation")
    steps = [("search-patient", ["p1", "nao", "area"]), ("restore-island-2", ["nao", "p1", "s1", "e1"]),
             ("resume-nominal-flow", []), ("execute-pose", ["nao", "p1", "s1", "e1"])]
    assert told_recovery(info, "patient-left p1", steps) == (
        "patient-left p1: the robot does search-patient p1 nao area, then island exercise starts again at "
        "exercise-ready (next: execute-pose nao p1 s1 e1)")


def test_an_island_that_resumes_says_what_it_keeps_as_it_was():
    info = _info("group-quiz")
    quiz = next(i for i in info.islands if i.name == "quiz")
    steps = [("wake-gently", ["bob"]), (quiz.restorer, []), ("resume-nominal-flow", []),
             ("ask-question", ["bob", "robot"])]
    told = told_recovery(info, "resident-dozes bob", steps)
    assert told.startswith("resident-dozes bob: the robot does wake-gently bob, then island quiz goes on at quiz, "
                           "with turn and questions-asked as they were")
    assert "restore" not in told and "resume-nominal-flow" not in told


@pytest.mark.parametrize("scenario", sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml")))
def test_every_island_of_every_shipped_model_is_told_in_its_own_names(scenario):
    info = _info(scenario)
    for island in info.islands:
        told = told_recovery(info, "an-event", [(island.restorer, []), ("resume-nominal-flow", [])])
        assert f"island {island.name} " in told and island.restoration_point in told and island.restorer not in told


def test_a_plans_bookkeeping_steps_are_said_with_the_words_of_the_recovery_told():
    """The Run panel's plan says restore-island-k and resume-nominal-flow so, from the server (one wording)."""
    words = bookkeeping_in_words(_info("group-quiz"))
    quiz = next(i for i in _info("group-quiz").islands if i.name == "quiz")
    assert words[quiz.restorer] == "island quiz goes on at quiz, with turn and questions-asked as they were"
    assert words["resume-nominal-flow"] == "back to the flow"
    assert bookkeeping_in_words(_info("rehabilitation"))["restore-island-2"] == (
        "island exercise starts again at exercise-ready")


def test_an_event_before_any_island_goes_on_where_it_stopped_and_no_plan_says_so():
    info = _info("rehabilitation")
    assert told_recovery(info, "patient-left p1", [("resume-nominal-flow", []), ("detect-patient", ["nao", "p1"])]) == (
        "patient-left p1: the robot does nothing first, then the session goes on where it stopped "
        "(next: detect-patient nao p1)")
    assert told_recovery(info, "patient-left p1", None) == "patient-left p1: no recovery was found; the session stops"


def _recoveries(scenario: str):
    """Each event of the shipped model, with its first binding, after the middle step of the first
    problem's plan, and the recovery Kairos plans for it (as pelea check plays them)."""
    from pelea_py.app.recoveries import states_along
    from pelea_py.core.task import Task
    from pelea_py.core.usecase import interrupt_nominal_flow
    from pelea_py.planners.kairos import KairosPlanner, first_plan

    compiled = compile_file(SCENARIOS / scenario / "model.xml")
    domain, problem = compiled.files["domain.pddl"], compiled.files[compiled.problem_files()[0]]
    info = UseCaseInfo.parse(compiled.files["usecase.yaml"])
    plan, _ = first_plan(domain, problem, 30)
    assert plan, scenario
    task, planner = Task.from_texts(domain, problem), KairosPlanner(domain, problem, timeout=30)
    middle = states_along(task, plan, task.initial_state())[len(plan) // 2]
    objects = {o.name: o.type for o in compiled.model.problems[0].objects}
    for event in info.events.values():
        args = [next(o for o, kind in objects.items() if compiled.model.is_subtype(kind, want)) for _, want in event.params]
        interrupted = interrupt_nominal_flow(info.apply_event(middle, event.name, args))
        recovery, _ = first_plan(domain, planner.problem_text(interrupted), 30)
        yield info, event, " ".join([event.name, *args]), recovery


@pytest.mark.parametrize("scenario", sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml")
                                            if "<event " in p.read_text()))
def test_every_shipped_event_is_told_with_its_corrective_actions_and_its_island(scenario):
    for info, event, happened, recovery in _recoveries(scenario):
        steps = [(s.name, s.args) for s in recovery] if recovery else None
        told = told_recovery(info, happened, steps)
        assert told.startswith(f"{happened}: "), told
        assert "restore-island" not in told and "resume-nominal-flow" not in told, told
        done = [s.name for s in recovery or []]
        turns = {i.restorer for i in info.islands} | {"resume-nominal-flow"}
        first = done[: next((k for k, name in enumerate(done) if name in turns), len(done))]
        assert all(name in told for name in first if name in event.corrective_actions), (first, told)
        assert any(name in first for name in event.corrective_actions) or not event.corrective_actions or \
            recovery is None, (scenario, happened, done)  # the recovery starts with the event's own actions
        restored = [i for i in info.islands if i.restorer in done]
        if restored:
            assert f"island {restored[0].name} " in told, told
