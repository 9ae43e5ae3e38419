"""Every restorer of every shipped model, both targets: it restarts its island for every object.

Checked on the generated PDDL with an independent parser (AI-Planning ``pddl``): no parameters
(the planner cannot choose one binding to undo), a universally quantified delete of every
internal, non-persistent predicate the island's actions add. Then in the two-child free-play
scenario, on the states themselves: after an upset the restorer leaves no invitation and no
finished activity for either child, gives every child their choice back, and the recovery plan,
validated by unified-planning, reaches the goal.
"""

from __future__ import annotations

import pddl
import pytest
from pddl.logic.base import Not as PddlNot
from pddl.logic.effects import Forall as PddlForall

from compiler.model import FactKind
from compiler.reader import read_model
from pelea_py.core.task import Task
from pelea_py.core.usecase import UseCaseInfo, interrupt_nominal_flow
from pelea_py.planners.up_engines import is_valid, plan_from_steps, solve
from tests.conftest import SCENARIO_NAMES, model_path

WITH_ISLANDS = [n for n in SCENARIO_NAMES if read_model(model_path(n)).islands]


def _effects(action) -> list:
    effect = action.effect
    return list(getattr(effect, "operands", [effect]))


def _quantified_deletes(action) -> set[str]:
    deleted = set()
    for effect in _effects(action):
        if isinstance(effect, PddlForall) and isinstance(effect.effect, PddlNot):
            deleted.add(effect.effect.argument.name)
        elif isinstance(effect, PddlNot) and not effect.argument.terms:
            deleted.add(effect.argument.name)
    return deleted


@pytest.mark.parametrize("target", ["numeric", "classical"])
@pytest.mark.parametrize("name", WITH_ISLANDS)
def test_every_restorer_has_no_parameters_and_deletes_every_instance(compiled_dir, name, target):
    model = read_model(model_path(name))
    domain = pddl.parse_domain(compiled_dir(name, target) / "domain.pddl")
    actions = {a.name: a for a in domain.actions}
    for island in model.islands:
        restorer = actions[f"restore-island-{island.number}"]
        assert restorer.parameters == ()
        added = {f.predicate for a in model.actions_in(island.number) for f in a.effects.add}
        internal = {p for p in added if model.predicates[p].kind is FactKind.INTERNAL
                    and not model.predicates[p].persistent}
        given_back = {e.name for e in _effects(restorer) if not isinstance(e, (PddlNot, PddlForall))
                      and hasattr(e, "terms") and not e.terms}
        given_back |= {e.effect.name for e in _effects(restorer) if isinstance(e, PddlForall)
                       and not isinstance(e.effect, PddlNot) and hasattr(e.effect, "terms")}
        assert internal - given_back <= _quantified_deletes(restorer), (island.name, internal)


def _free_play(compiled_dir, target: str):
    out = compiled_dir("free-play", target)
    return Task.from_files(out / "domain.pddl", out / "problem.pddl"), UseCaseInfo.load(out / "usecase.yaml")


def _run(task: Task, state, steps):
    for name, args in steps:
        state = task.apply(state, name, args)
        assert state is not None, f"{name} {args} not applicable"
    return state


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_an_upset_in_the_play_restarts_every_invitation_for_both_children(compiled_dir, target):
    task, info = _free_play(compiled_dir, target)
    nominal = solve(task.problem)
    assert nominal.solved, nominal.status
    names = [n for n, _ in nominal.steps]
    second_invitation = [i for i, n in enumerate(names) if n == "invite-child"][1]
    state = _run(task, task.initial_state(), nominal.steps[: second_invitation + 1])  # one done, one invited
    assert any(f[0] == "activity-done" for f in state.facts) and any(f[0] == "invited" for f in state.facts)
    state = interrupt_nominal_flow(info.apply_event(state, "child-upset", ["ana"]))
    after = Task(task.problem_from(state))

    restored = _run(after, state, [("comfort-child", ["ana"]), ("restore-island-1", [])])

    assert not any(f[0] in ("invited", "activity-done") for f in restored.facts)  # for every child
    assert {("choice-open", "ana"), ("choice-open", "ben"), ("play-time",)} <= restored.facts
    recovery = solve(after.problem)
    assert recovery.solved, recovery.status
    assert [n for n, _ in recovery.steps][:2] == ["comfort-child", "restore-island-1"]
    assert is_valid(after.problem, plan_from_steps(after.problem, recovery.steps))
    assert [n for n, _ in recovery.steps].count("invite-child") == 2  # both rounds again, each invited


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_an_upset_in_the_closing_phase_goes_on_with_the_goodbyes(compiled_dir, target):
    task, info = _free_play(compiled_dir, target)
    nominal = solve(task.problem)
    names = [n for n, _ in nominal.steps]
    state = _run(task, task.initial_state(), nominal.steps[: names.index("say-goodbye") + 1])
    state = interrupt_nominal_flow(info.apply_event(state, "child-upset", ["ben"]))
    after = Task(task.problem_from(state))

    recovery = solve(after.problem)

    assert recovery.solved, recovery.status
    assert [n for n, _ in recovery.steps] == ["comfort-child", "resume-nominal-flow", "say-goodbye"]
    assert is_valid(after.problem, plan_from_steps(after.problem, recovery.steps))


def test_a_model_whose_restoration_point_an_event_destroys_is_refused(tmp_path):
    from compiler import ModelError, compile_file

    text = model_path("free-play").read_text().replace(
        '<unexpected><add predicate="child-upset" args="?c"/></unexpected>',
        '<unexpected><add predicate="child-upset" args="?c"/><delete predicate="child-present" args="?c"/></unexpected>')
    (tmp_path / "model.xml").write_text(text)
    with pytest.raises(ModelError) as error:
        compile_file(tmp_path / "model.xml")
    line = text.splitlines().index(next(row for row in text.splitlines() if 'delete predicate="child-present"' in row)) + 1
    assert str(error.value) == (
        f"{tmp_path / 'model.xml'}:{line}: event 'child-upset' deletes (child-present ?c), which island 'play' needs "
        "at its restoration point 'free-play', and no corrective action of 'child-upset' adds it back: after "
        "'child-upset' in that island the session could not be recovered; add it to a corrective action's effects")
