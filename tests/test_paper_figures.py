"""The generated rehabilitation actions are the paper's figures, up to ordering and whitespace.

The figures are transcribed from ``shared/reference`` with their typesetting slips
mended (``?r-robot`` for ``?r - robot``, ``greeted_patient`` for the
``greeted-patient`` of Figure 3, the split ``greet-pa tient`` heading). Figure 6
was printed before section 5 introduced ``(can-continue)``, which the paper adds
to every nominal action; Figure 10 is not in the text, so its expectation is the
text's description of the restorer. Figure 8 gets one conjunct the paper does not
print, ``(or (can-continue) (= (island-number) 1))``: with two islands, the paper's
``(or (can-continue) (restore))`` lets a restore of the exercise island re-enter the
greeting island (the patient greeted again mid-exercise; see
``test_a_restore_re_enters_only_its_own_island``). Both sides go through AI-Planning's parser.
"""

from __future__ import annotations

import pddl

FIGURE_6 = """
(:action start-training
 :parameters (?r - robot ?p - patient ?tr - location ?s - session)
 :precondition (and (detected-patient ?r ?p) (identified-patient ?r ?p) (greeted-patient ?r ?p)
                    (at-training-area ?r ?tr) (at-training-area ?p ?tr)
                    (can-continue))
 :effect (started-session ?r ?p ?s))
"""

FIGURE_8 = """
(:action greet-patient
 :parameters (?r - robot ?p - patient)
 :precondition (and (detected-patient ?r ?p) (identified-patient ?r ?p) (or (can-continue) (restore))
                    (or (can-continue) (= (island-number) 1)))
 :effect (and (greeted-patient ?r ?p) (can-continue) (not (restore)) (assign (island-number) 1)))
"""

# Section 5: requires (restore-action) and the island number, deletes what the island's
# actions added except persistent facts, adds (restore) and removes (restore-action). Figure 10
# itself is not in the text; the deletes quantify over every object, so that the island restarts
# for everyone (with one parameter per variable the planner would pick one binding to undo).
FIGURE_10 = """
(:action restore-island-1
 :parameters ()
 :precondition (and (restore-action) (= (island-number) 1))
 :effect (and (forall (?robot - robot ?patient - patient) (not (greeted-patient ?robot ?patient)))
              (forall (?robot - robot ?patient - patient ?session - session)
                      (not (started-session ?robot ?patient ?session)))
              (restore) (not (restore-action))))
"""

HEADER = """
(define (domain rehabilitation)
  (:requirements :strips :typing :disjunctive-preconditions :conditional-effects :fluents)
  (:types agent location session exercise - object robot patient - agent)
  (:predicates (detected-patient ?r - robot ?p - patient) (identified-patient ?r - robot ?p - patient)
               (greeted-patient ?r - robot ?p - patient) (at-training-area ?a - agent ?l - location)
               (started-session ?r - robot ?p - patient ?s - session)
               (can-continue) (restore) (restore-action))
  (:functions (island-number))
"""


def _parse_figure(tmp_path, text: str):
    path = tmp_path / "figure.pddl"
    path.write_text(HEADER + text + ")\n")
    return pddl.parse_domain(path).actions


def _conjuncts(formula) -> set[str]:
    operands = getattr(formula, "operands", None)
    if type(formula).__name__ == "And" and operands is not None:
        return {str(o) for o in operands}
    return {str(formula)}


def _same_action(generated, expected) -> None:
    assert generated.name == expected.name
    assert [(str(t), sorted(t.type_tags)) for t in generated.parameters] == [
        (str(t), sorted(t.type_tags)) for t in expected.parameters
    ]
    assert _conjuncts(generated.precondition) == _conjuncts(expected.precondition)
    assert _conjuncts(generated.effect) == _conjuncts(expected.effect)


def _generated(compiled_dir, name: str):
    domain = pddl.parse_domain(compiled_dir("rehabilitation", "numeric") / "domain.pddl")
    return next(a for a in domain.actions if a.name == name)


def test_start_training_is_figure_6(compiled_dir, tmp_path):
    (expected,) = _parse_figure(tmp_path, FIGURE_6)
    _same_action(_generated(compiled_dir, "start-training"), expected)


def test_greet_patient_is_figure_8(compiled_dir, tmp_path):
    (expected,) = _parse_figure(tmp_path, FIGURE_8)
    _same_action(_generated(compiled_dir, "greet-patient"), expected)


def test_island_1_restorer_is_figure_10(compiled_dir, tmp_path):
    (expected,) = _parse_figure(tmp_path, FIGURE_10)
    _same_action(_generated(compiled_dir, "restore-island-1"), expected)


def test_the_comparison_notices_a_missing_flag(compiled_dir, tmp_path):
    (expected,) = _parse_figure(tmp_path, FIGURE_8.replace("(not (restore))", ""))
    generated = _generated(compiled_dir, "greet-patient")
    assert _conjuncts(generated.effect) != _conjuncts(expected.effect)


def test_a_restore_re_enters_only_its_own_island(compiled_dir):
    """After the patient leaves mid-exercise, Kairos' first plan with the paper's Figure 8 alone greets
    her again (re-entering the greeting island for its (can-continue)); with the island's own test it
    goes on with the poses, as the paper's session does."""
    from compiler.drawn_flow import leaves_drawn_flow
    from compiler.reader import read_model
    from pelea_py.core.task import Task
    from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
    from pelea_py.planners.kairos import KairosPlanner, first_plan
    from tests.conftest import model_path

    out = compiled_dir("rehabilitation", "numeric")
    domain, problem = (out / "domain.pddl").read_text(), (out / "problem.pddl").read_text()
    task, info = Task.from_texts(domain, problem), UseCaseInfo.load(out / "usecase.yaml")
    plan, _ = first_plan(domain, problem, 10)
    state = task.initial_state()
    for step in plan[: [s.name for s in plan].index("execute-pose") + 1]:
        state = task.apply(state, step.name, step.args)
    left = interrupt_nominal_flow(info.apply_event(state, "patient-left", ["p1"]))
    paper = domain.replace("(or (can-continue) (= (island-number) 1))", "")
    assert paper != domain

    recoveries = {}
    for name, text in (("guarded", domain), ("paper", paper)):
        steps, _ = first_plan(text, KairosPlanner(text, problem).problem_text(left), 10)
        recoveries[name] = [s.name for s in steps]

    assert recoveries["guarded"][:3] == ["search-patient", "restore-island-2", "execute-pose"]
    assert "greet-patient" in recoveries["paper"]  # the hole the extra conjunct closes
    model = read_model(model_path("rehabilitation"))
    assert leaves_drawn_flow(model, [(n, []) for n in ["detect-patient", "identify-patient", "greet-patient",
                             "go-to-training-area", "start-training", "execute-pose", *recoveries["guarded"]]],
                             "session-1") is None
