"""Warnings: what compiles but may not be what the expert meant.

A variable written once in an action becomes one more action parameter that the
planner binds to any object of its type — deliberate for a free choice (the
session ``?s`` of start-training), a slip when it is a typo (``?pt`` for ``?p``).
It is flagged when nothing else in the model uses that variable, or when it is
one letter away from another variable of the same action. An event that
changes an internal fact changes what the robot cannot sense: monitoring never
learns of it. An added fact whose predicate the target state lists with other
variables never makes that state: the action adds a fact the flow never reads
(``(at-location ?res ?g)`` into a state of ``(at-location ?res ?l)``), unless
the source state binds that variable (``(turn ?next)`` of the next seat's resident).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Iterator

from compiler.errors import ModelWarning, SourceRef
from compiler.formalize import Formalizer
from compiler.model import Action, CorrectiveAction, Effects, Fact, FactKind, UseCase


def slips(model: UseCase) -> list[ModelWarning]:
    warnings = _variables_used_once(model)
    warnings += _events_changing_internal_facts(model)
    warnings += _actions_changing_nothing(model)
    warnings += _untyped_parameters(model)
    warnings += _effects_missing_their_target(model)
    return sorted(warnings, key=lambda w: w.where.line)


def _effect_args(effects: Effects) -> Iterator[tuple[str, ...]]:
    for fact in (*effects.add, *effects.delete):
        yield fact.args
    for update in effects.numeric:
        yield update.args


def _nominal_args(model: UseCase, action: Action) -> Iterator[tuple[str, ...]]:
    yield from _precondition_args(model, action)
    yield from _effect_args(action.effects)


def _precondition_args(model: UseCase, action: Action) -> Iterator[tuple[str, ...]]:
    """The arguments the action's source state binds: its facts, enablings and loop tests."""
    state = model.states.get(action.source)
    if state is not None:
        yield from (f.args for f in state.facts)
    for enabling in (action.enabling, state.enabling if state else None):
        if enabling is not None:
            yield enabling.args
    for loop in model.for_loops:
        if loop.state == action.source:
            yield loop.counter_args
            yield loop.bound_args
    for while_loop in model.while_loops:
        if while_loop.state == action.source:
            yield while_loop.until.args


def _corrective_args(corrective: CorrectiveAction) -> Iterator[tuple[str, ...]]:
    yield from (f.args for f in corrective.preconditions)
    yield from _effect_args(corrective.effects)


def _variables(argument_lists: Iterable[tuple[str, ...]]) -> Counter[str]:
    return Counter(a for args in argument_lists for a in args if a.startswith("?"))


def _one_letter_apart(a: str, b: str) -> bool:
    """An edit of one letter (substitution, insertion, deletion or swap), for names of 3+ letters."""
    a, b = a.lstrip("?"), b.lstrip("?")
    if a == b or max(len(a), len(b)) < 3 or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1 and a[diff[0]] == b[diff[1]]
                                  and a[diff[1]] == b[diff[0]])
    short, long_ = sorted((a, b), key=len)
    return any(long_[:i] + long_[i + 1 :] == short for i in range(len(long_)))


def _variables_used_once(model: UseCase) -> list[ModelWarning]:
    owners: list[tuple[str, SourceRef, Counter[str]]] = [
        (a.name, a.where, _variables(_nominal_args(model, a))) for a in model.actions
    ]
    owners += [
        (c.name, c.where, _variables(_corrective_args(c))) for e in model.events for c in e.corrective_actions
    ]
    everywhere: Counter[str] = Counter()
    for _, _, counts in owners:
        everywhere.update(counts.keys())
    warnings = []
    for name, where, counts in owners:
        for variable, uses in counts.items():
            if uses != 1:
                continue
            near = sorted(v for v in counts if v != variable and _one_letter_apart(v, variable))
            if near:
                hint = f"is it a typo of {near[0]}?"
            elif everywhere[variable] == 1:
                hint = "no other action uses it: is it a typo?"
            else:
                continue
            warnings.append(ModelWarning(
                where,
                f"in '{name}', {variable} is used once, so it becomes a parameter the planner may bind to any "
                f"object; {hint}",
            ))
    return warnings


def _events_changing_internal_facts(model: UseCase) -> list[ModelWarning]:
    warnings = []
    for event in model.events:
        changed: list[Fact] = [*event.adds, *event.deletes]
        for fact in changed:
            if model.predicates[fact.predicate].kind is FactKind.INTERNAL:
                warnings.append(ModelWarning(
                    fact.where,
                    f"event '{event.name}' changes internal fact '{fact.predicate}', which the robot cannot sense: "
                    "monitoring never learns of it (the island's restorer undoes internal facts); make it sensed, "
                    "or leave it to the corrective action",
                ))
    return warnings


def _actions_changing_nothing(model: UseCase) -> list[ModelWarning]:
    """An action whose PDDL has no effect leaves every fact as it was: a plan never needs it, so the
    robot is never sent to do it. Judged on the compiled action, not on what the model writes: the
    compiler gives effects of its own to a loop's last action (a round counted) and to an action
    leaving a restoration point or the islands (the flow's flags)."""
    formalizer = Formalizer(model)
    warnings = []
    for action in model.actions:
        effects = action.effects
        if effects.add or effects.delete or effects.numeric or formalizer.nominal_action(action).effects:
            continue
        into = f" to state '{action.target}'" if action.target else ""
        warnings.append(ModelWarning(
            action.where,
            f"action '{action.name}' changes no fact, so no plan needs it and the robot is never sent to do it; "
            f"give it the effects of going from state '{action.source}'{into}, or remove it",
        ))
    return warnings


def _untyped_parameters(model: UseCase) -> list[ModelWarning]:
    """In a model with types, a parameter without one takes any object: the planner may put the robot
    where a person was meant (a resident calling herself)."""
    if not model.typed:
        return []
    owners = [(f"predicate '{s.name}'", s.where, s.params) for s in model.predicates.values()]
    owners += [(f"function '{s.name}'", s.where, s.params) for s in model.functions.values()]
    owners += [(f"event '{e.name}'", e.where, e.params) for e in model.events]
    kinds = ", ".join(t.name for t in model.types[:3]) + (", …" if len(model.types) > 3 else "")
    return [ModelWarning(where, f"parameter '{p.name}' of {owner} has no type, so any object fits there, whatever its "
                                f"type ({kinds}); give it type=\"…\"")
            for owner, where, params in owners for p in params if p.type is None]


def _effects_missing_their_target(model: UseCase) -> list[ModelWarning]:
    """An add effect of a predicate the target state lists, but with other variables: a typo (``?g``
    for ``?l``) that compiles, gives the action one more parameter and never makes the state."""
    warnings = []
    for action in model.actions:
        target = model.states.get(action.target) if action.target else None
        if target is None or action.target == action.source:  # a self-loop moves its state's binding on
            continue
        uses = _variables(_nominal_args(model, action))
        bound = _variables(_precondition_args(model, action))
        for fact in action.effects.add:
            listed = [f for f in target.facts if f.predicate == fact.predicate and not f.negated
                      and len(f.args) == len(fact.args)]
            if not listed or any(f.args == fact.args for f in listed):
                continue
            closest = max(listed, key=lambda f: sum(a == b for a, b in zip(f.args, fact.args)))
            meant = next(((a, b) for a, b in zip(fact.args, closest.args) if a != b and a.startswith("?")), None)
            if meant is None or uses[meant[0]] == 1:  # used once: said by _variables_used_once already
                continue
            if bound[meant[0]]:  # a value the source state binds (the next seat's resident): deliberate
                continue
            warnings.append(ModelWarning(
                fact.where,
                f"in '{action.name}', the effect ({' '.join([fact.predicate, *fact.args])}) never makes state "
                f"'{target.id}', which has ({' '.join([closest.predicate, *closest.args])}): is {meant[0]} meant to "
                f"be {meant[1]}?",
            ))
    return warnings
