"""Whether a plan follows the drawn flow: the first step where it leaves it, in the expert's words.

A state is a set of facts, not an exclusive phase: when nothing a state requires is false in another
one, the planner may run that state's actions from there — greetings mixed into a quiz, the session
opened again mid-quiz. The compiled model is still correct PDDL, so only the plan shows it. The walk
starts at the workflow's start and follows each step's arrow: a step whose action does not leave the
state the session is in is where the plan leaves the drawn flow. The warning names the step, both
states, and the fact that would keep them apart: one the state requires that the way out of it
deletes (as an enabling group's phase fact does).

Given the facts that hold before each step, the walk also lets a plan pass over arrows that would
change nothing (the docs' "the planner may skip steps whose effects still hold": after the patient
is brought back to the training area, going there is not repeated). A loop's last action and its
exit are never passed over: that would be a loop body skipped. Actions the compiler adds are not arrows of the
flow: a restorer sends the session to its island's restoration point, corrective actions and
``resume-nominal-flow`` leave it where it was. A workflow with no start (an IPC domain written as
facets of its objects) has no session path to walk.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from compiler.errors import ModelWarning
from compiler.formalize import Formalizer, restorer_name
from compiler.model import Action, Fact, UseCase

Step = tuple[str, Sequence[str]]
GroundFact = tuple[str, ...]


def leaves_drawn_flow(model: UseCase, steps: Sequence[Step], problem: str, plan: str = "its plan",
                      facts_before: Sequence[frozenset[GroundFact]] | None = None) -> ModelWarning | None:
    """The first step of ``steps`` (a plan for ``problem``) whose action is not an arrow out of the state
    the session is in, as a warning at that action; None when the plan follows the flow. ``plan`` says
    which plan it is (a recovery's: the steps done, then the plan after the event); ``facts_before[i]``,
    when given, the facts holding before step i, so that arrows changing nothing may be passed over."""
    if model.start is None:
        return None
    actions = {a.name.lower(): a for a in model.actions}
    restored_to = {restorer_name(i).lower(): i.restoration_point for i in model.islands}
    current = model.start
    taken: dict[str, tuple[int, Action]] = {}  # state -> the last step that left it
    for number, (name, args) in enumerate(steps, 1):
        action = actions.get(name.lower())
        if action is None:
            current = restored_to.get(name.lower(), current)
            continue
        if action.source != current and facts_before is not None and number <= len(facts_before):
            seed = dict(zip(_parameters(model, action.name), (a.lower() for a in args)))
            current = _passed_over(model, current, action.source, facts_before[number - 1], seed)
        if action.source != current:
            return _departure(model, f"problem '{problem}': {plan}", steps, number, action, current,
                              taken.get(action.source))
        taken[current] = (number, action)
        if action.target is None:
            return None  # an open end: the drawing says no more
        current = action.target
    return None


def _parameters(model: UseCase, action: str) -> list[str]:
    """The compiled action's parameter variables, in the order a plan's step gives their values."""
    compiled = next(a for a in Formalizer(model).domain().actions if a.name == action)
    return [variable for variable, _ in compiled.parameters]


def _passed_over(model: UseCase, current: str, wanted: str, facts: frozenset[GroundFact], seed: dict[str, str]) -> str:
    """``wanted`` when a path of arrows that change nothing in ``facts`` leads there from ``current``; a
    variable the arrow shares with the step taken from ``wanted`` (``seed``) names the same object."""
    looped = {name for loop in model.for_loops for name in (loop.last, loop.exit)}
    looped |= {loop.exit for loop in model.while_loops}
    seen, frontier = {current}, [current]
    while frontier:
        state = frontier.pop()
        for arrow in model.actions:
            if (arrow.source != state or arrow.target is None or arrow.target in seen or arrow.name in looped
                    or arrow.effects.numeric or not _changes_nothing(arrow, facts, seed)):
                continue
            if arrow.target == wanted:
                return wanted
            seen.add(arrow.target)
            frontier.append(arrow.target)
    return current


def _changes_nothing(action: Action, facts: frozenset[GroundFact], seed: dict[str, str]) -> bool:
    """Some binding (extending ``seed``) makes every fact the action adds hold already, and none it deletes."""
    for binding in _bindings(action.effects.add, facts, dict(seed)):
        deleted = [_ground(f, binding) for f in action.effects.delete]
        held = {tuple(part.lower() for part in f) for f in facts}
        if not any(d is not None and tuple(p.lower() for p in d) in held for d in deleted):
            return True
    return False


def _bindings(added: Sequence[Fact], facts: frozenset[GroundFact], binding: dict[str, str]) -> Iterator[dict[str, str]]:
    if not added:
        yield binding
        return
    first, rest = added[0], added[1:]
    for fact in facts:
        if fact[0].lower() != first.predicate.lower() or len(fact) != len(first.args) + 1:
            continue
        extended = dict(binding)
        pairs = zip(first.args, (v.lower() for v in fact[1:]))
        if all(extended.setdefault(a, v) == v if a.startswith("?") else a.lower() == v for a, v in pairs):
            yield from _bindings(rest, facts, extended)


def _ground(fact: Fact, binding: dict[str, str]) -> GroundFact | None:
    """The fact with its variables bound, or None when one is not."""
    args = [binding.get(a) if a.startswith("?") else a for a in fact.args]
    ground = [a for a in args if a is not None]
    return (fact.predicate, *ground) if len(ground) == len(args) else None


def _departure(model: UseCase, plan: str, steps: Sequence[Step], number: int, action: Action, current: str,
               left_by: tuple[int, Action] | None) -> ModelWarning:
    where = f"after step {number - 1} ({_step(steps[number - 2])})" if number > 1 else "at the start"
    said = (f"{plan} leaves the drawn flow at step {number} ({_step(steps[number - 1])}): "
            f"'{action.name}' leaves state '{action.source}', but {where} the session is in state '{current}'")
    return ModelWarning(action.where, f"{said}; {_keep_apart(model, action.source, current, left_by)}")


def _keep_apart(model: UseCase, source: str, current: str, left_by: tuple[int, Action] | None) -> str:
    """The fact that would keep the two states apart: one the way out of ``source`` deletes, when the
    session was there and left; else one the way into ``source`` adds."""
    if left_by is not None:
        return (f"nothing '{source}' requires is false in '{current}': let '{left_by[1].name}' (step {left_by[0]}) "
                f"delete a fact that '{source}' requires, such as an enabling fact of its phase")
    into = next((a for a in model.actions if a.target == source and a.source != source), None)
    if into is None:
        return f"nothing '{source}' requires is false in '{current}': give '{source}' a fact that holds only there"
    return (f"everything '{source}' requires already holds in '{current}': give '{source}' a fact that "
            f"'{into.name}' adds, such as an enabling fact of its phase")


def _step(step: Step) -> str:
    name, args = step
    return " ".join([name, *args])
