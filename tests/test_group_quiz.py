"""The group quiz recovers the way a therapist would, after an event at every step, for every resident.

For each target, each step of the nominal plan and each event (each resident for the events that
name one): the event is applied to the state the step reached, the in-process planner plans the
recovery, and the whole session (the steps done, then the recovery) is judged by rules read off
the trace only, not off the compiler:

* the goal is reached;
* in the quiz (resume style), the first question after the event goes to the resident whose turn
  it was, and every resident passes the turn exactly the model's number of rounds;
* no two residents ever have a question open at once;
* in the welcome (restart style), the robot greets everyone again after the restore;
* every step follows the drawn flow (a restorer goes back to its restoration point).
"""

from __future__ import annotations

import pytest

from compiler.drawn_flow import leaves_drawn_flow
from compiler.reader import read_model
from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.kairos import KairosPlanner
from tests.conftest import model_path

RESIDENTS = ("ann", "bob", "cid")
ROUNDS = 2  # the problem's questions (6) over its three residents
EVENTS = [(name, [r]) for name in ("resident-dozes", "resident-leaves") for r in RESIDENTS] + [("loud-noise", [])]

Steps = list[tuple[str, tuple[str, ...]]]


@pytest.fixture(scope="module", params=["numeric", "classical"])
def quiz(request, compiled_dir):
    out = compiled_dir("group-quiz", request.param)
    planner = KairosPlanner.for_files(out / "domain.pddl", out / "problem.pddl")
    task = Task.from_files(out / "domain.pddl", out / "problem.pddl")
    nominal = planner.plan(task.initial_state())
    assert nominal.steps is not None, nominal.status
    yield task, UseCaseInfo.load(out / "usecase.yaml"), planner, [(s.name, tuple(s.args)) for s in nominal.steps]
    planner.release()


def _turn_holder(state) -> str | None:
    return next((f[1] for f in state.facts if f[0] == "turn"), None)


def _questions_one_at_a_time(steps: Steps) -> None:
    open_for: str | None = None
    for name, args in steps:
        if name == "ask-question":
            assert open_for is None, f"a question to {args[0]} while {open_for}'s is open: {steps}"
            open_for = args[0]
        elif name == "give-feedback" or name.startswith("restore-island"):
            open_for = None


def _rounds_per_resident(steps: Steps) -> dict[str, int]:
    return {r: sum(1 for name, args in steps if name == "pass-turn" and args[0] == r) for r in RESIDENTS}


def _everyone_greeted_after_the_last_restart(steps: Steps) -> None:
    last = max((i for i, (name, _) in enumerate(steps) if name == "restore-island-1"), default=None)
    if last is not None:
        greeted = {args[0] for name, args in steps[last:] if name == "greet-resident"}
        assert greeted == set(RESIDENTS), f"after the welcome restarts only {sorted(greeted)} are greeted: {steps}"


def _session_after(quiz, step: int, event: str, args: list[str]) -> tuple[Steps, str | None, bool]:
    """The steps of a session interrupted after ``step``, whose turn it was, and whether it reached the goal."""
    task, info, planner, nominal = quiz
    state = task.initial_state()
    for name, step_args in nominal[: step + 1]:
        state = task.apply(state, name, step_args)
    in_quiz = any(n == "start-quiz" for n, _ in nominal[: step + 1]) and not any(
        n == "end-quiz" for n, _ in nominal[: step + 1])
    turn = _turn_holder(state) if in_quiz else None
    state = interrupt_nominal_flow(info.apply_event(state, event, args))
    recovery = planner.plan(state)
    assert recovery.steps is not None, f"no recovery after step {step} {nominal[step]} and {event} {args}: {recovery}"
    steps = [(s.name, tuple(s.args)) for s in recovery.steps]
    reached = task.reaches_goals(state, steps)
    return [*nominal[: step + 1], ("<event>", (event, *args)), *steps], turn, reached


def test_the_nominal_session_runs_the_rounds_in_seat_order(quiz):
    *_, nominal = quiz
    asked = [args[0] for name, args in nominal if name == "ask-question"]
    assert asked == list(RESIDENTS) * ROUNDS


@pytest.mark.parametrize(("event", "args"), EVENTS, ids=[" ".join([e, *a]) for e, a in EVENTS])
def test_an_event_at_every_step_is_recovered_as_a_therapist_would(quiz, event, args):
    *_, nominal = quiz
    model = read_model(model_path("group-quiz"))
    for step in range(len(nominal)):
        steps, turn, reached = _session_after(quiz, step, event, args)
        assert reached, f"the goal is not reached after {event} {args} at step {step}: {steps}"
        assert leaves_drawn_flow(model, steps, "three-residents") is None, steps
        _questions_one_at_a_time(steps)
        assert _rounds_per_resident(steps) == dict.fromkeys(RESIDENTS, ROUNDS), steps
        _everyone_greeted_after_the_last_restart(steps)
        after = steps[steps.index(("<event>", (event, *args))) + 1:]
        if turn is not None:
            done = sum(1 for n, _ in nominal[: step + 1] if n == "pass-turn")
            first_asked = next((a[0] for n, a in after if n == "ask-question"), None)
            expected = turn if done < ROUNDS * len(RESIDENTS) else None  # after the last round: no question
            assert first_asked == expected, f"{turn}'s turn was interrupted at step {step}, {first_asked} asked: {after}"
