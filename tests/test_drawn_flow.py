"""The drawn flow is the law: ``pelea check`` plans each problem and walks the plan along the workflow.

Each trap a group-activity author fell into (phases mixed, the turn passed with no question, a second
invitation before the first activity, the session opened again mid-quiz after a restart) is a model
that compiles clean; check flags it at the action that leaves the flow, naming the step, both states
and the fact that would keep them apart — the last one only in a recovery, which check finds by playing
every event after every step. Plans that follow the flow, with the compiler's own recovery actions in
between, and arrows passed over because they would change nothing, are not flagged.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from compiler.drawn_flow import leaves_drawn_flow
from compiler.reader import read_model
from tests.conftest import model_path

TRAPS = Path(__file__).resolve().parent / "models" / "flow_traps"

EXPECTED = {
    "phases-without-phase-facts": (
        'name="ask-question"',
        "problem 'three-residents': its plan leaves the drawn flow at step 1 (ask-question ann nao): 'ask-question' "
        "leaves state 'quiz', but at the start the session is in state 'waiting'; everything 'quiz' requires already "
        "holds in 'waiting': give 'quiz' a fact that 'start-quiz' adds, such as an enabling fact of its phase"),
    "answered-like-the-quiz": (
        'name="pass-turn"',
        "problem 'three-residents': its plan leaves the drawn flow at step 6 (pass-turn ann bob): 'pass-turn' leaves "
        "state 'answered', but after step 5 (start-quiz ann) the session is in state 'quiz'; everything 'answered' "
        "requires already holds in 'quiz': give 'answered' a fact that 'give-feedback' adds, such as an enabling "
        "fact of its phase"),
    "two-invitations-at-once": (
        'name="invite-child"',
        "problem 'two-children': its plan leaves the drawn flow at step 3 (invite-child ben nao drums): 'invite-child' "
        "leaves state 'free-play', but after step 2 (invite-child ana nao dance) the session is in state 'invited'; "
        "nothing 'free-play' requires is false in 'invited': let 'invite-child' (step 2) delete a fact that "
        "'free-play' requires, such as an enabling fact of its phase"),
    "session-opened-again": (
        'name="open-session"',
        "problem 'three-residents': after 'resident-leaves ann' at step 2 (greet-resident ann nao), the plan leaves "
        "the drawn flow at step 10 (open-session): 'open-session' leaves state 'waiting', but after step 9 "
        "(give-feedback ann nao) the session is in state 'answered'; nothing 'waiting' requires is false in "
        "'answered': let 'open-session' (step 1) delete a fact that 'waiting' requires, such as an enabling fact "
        "of its phase"),
}


def _line_of(path: Path, text: str) -> int:
    return next(i for i, row in enumerate(path.read_text().splitlines(), 1) if text in row)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_plan_leaving_the_drawn_flow_is_flagged_at_its_action(name):
    path = TRAPS / f"{name}.xml"
    element, message = EXPECTED[name]
    checked = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", str(path)],
                             capture_output=True, text=True, timeout=300)
    assert checked.returncode == 0, checked.stderr
    assert checked.stderr == f"{path}:{_line_of(path, element)}: warning: {message}\n"  # once for both targets
    assert "no errors, 1 warning(s)" in checked.stdout


def test_the_corpus_covers_every_trap_file():
    assert sorted(p.stem for p in TRAPS.glob("*.xml")) == sorted(EXPECTED)


def test_a_plan_along_the_flow_with_a_recovery_in_between_is_not_flagged():
    model = read_model(model_path("group-quiz"))
    steps = [("open-session", []), ("greet-resident", ["ann", "nao"]), ("start-quiz", ["ann"]),
             ("ask-question", ["ann", "nao"]),
             ("calm-group", []), ("restore-island-2", []),  # the compiler's, not arrows of the flow
             ("ask-question", ["ann", "nao"]), ("give-feedback", ["ann", "nao"]), ("pass-turn", ["ann", "nao", "bob"])]
    assert leaves_drawn_flow(model, steps, "three-residents") is None


def test_a_step_from_a_state_the_session_is_not_in_is_the_one_named():
    model = read_model(model_path("group-quiz"))
    steps = [("open-session", []), ("start-quiz", ["ann"]), ("greet-resident", ["bob", "nao"])]
    departure = leaves_drawn_flow(model, steps, "three-residents")
    assert departure is not None
    assert departure.where.line == _line_of(model_path("group-quiz"), 'name="greet-resident"')
    assert "at step 3 (greet-resident bob nao)" in departure.message
    assert "let 'start-quiz' (step 2) delete a fact that 'welcome' requires" in departure.message


def test_a_workflow_without_a_start_has_no_session_path_to_walk():
    model = read_model(model_path("logistics"))  # IPC actions drawn as facets of the objects
    assert model.start is None
    assert leaves_drawn_flow(model, [("drive-truck", ["t", "a", "b", "c"])] * 2, "p") is None


def test_an_arrow_that_would_change_nothing_may_be_passed_over():
    """The patient, brought back to the training area by search-patient, is not taken there again."""
    model = read_model(model_path("rehabilitation"))
    steps = [("detect-patient", ["nao", "p1"]), ("identify-patient", ["nao", "p1"]), ("greet-patient", ["nao", "p1"]),
             ("start-training", ["nao", "p1", "gym", "s1"])]
    there = frozenset({("detected-patient", "nao", "p1"), ("identified-patient", "nao", "p1"),
                       ("greeted-patient", "nao", "p1"), ("at-training-area", "nao", "gym"),
                       ("at-training-area", "p1", "gym")})
    assert leaves_drawn_flow(model, steps, "session-1") is not None  # without the facts: go-to-training-area skipped
    assert leaves_drawn_flow(model, steps, "session-1", facts_before=[frozenset()] * 3 + [there]) is None
    elsewhere = there - {("at-training-area", "p1", "gym")}
    assert leaves_drawn_flow(model, steps, "session-1", facts_before=[frozenset()] * 3 + [elsewhere]) is not None


def test_a_loop_body_is_never_passed_over():
    model = read_model(Path(__file__).resolve().parent / "models" / "leaves-restoration-point.xml")
    steps = [("look", ["robbie", "ann"]), ("finish", ["robbie", "ann"])]  # get-ready (the loop's exit) skipped
    assert leaves_drawn_flow(model, steps, "one", facts_before=[frozenset(), frozenset({("seen", "robbie", "ann")})])


def test_an_event_after_which_no_recovery_exists_is_said_at_the_event():
    """The compiler's recovery checks look at restoration points; the bow needs an audience the event sends
    away for good, and only playing the event shows it."""
    path = Path(__file__).resolve().parent / "models" / "dead-end-after-event.xml"
    checked = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", str(path)],
                             capture_output=True, text=True, timeout=300)
    assert checked.returncode == 0, checked.stderr
    assert checked.stderr == (
        f"{path}:{_line_of(path, '<event name=')}: warning: problem 'evening': after 'lights-off' at step 1 "
        "(start-show), no recovery exists: (bowed robbie) can never be reached: bow adds it, but needs "
        "(audience-present), which never holds: no action adds it, and the initial state does not have it\n")
