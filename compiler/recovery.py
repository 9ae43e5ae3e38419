"""Whether every exogenous event can be recovered from, wherever it happens: checked at compile time.

The rule the formalization follows (docs/model-format.md, "Where an event sends the session"):

* in an island, the corrective action runs, the island's restorer restarts the island for every
  object and the session goes on from its restoration point;
* before the first island, and in a closing phase after an island (an action leaving an island
  for a state outside every island sets ``island-number`` back to 0), there is nothing to
  restart: after the corrective action the flow resumes where it stopped.

So recovery in island *k* is impossible when its restoration point needs a fact that nothing can
make true again after the event: a fact the event deletes that no corrective action of the event
adds back, an internal fact the island's own actions add, which its restorer removes, or a
persistent fact the island's actions delete and none adds back (the restorer leaves persistent
facts as they are). Each is reported at the element that blocks recovery, naming the fact.
"""

from __future__ import annotations

from compiler.errors import ModelError
from compiler.formalize import restoration_point_needs
from compiler.model import ExogenousEvent, Fact, FactKind, Island, UseCase
from compiler.syntax import Domain


def check_recovery(model: UseCase, domain: Domain) -> None:
    """Raise ModelError where a restoration point can no longer be reached after an event."""
    if not model.events:
        return
    parameter_types = {a.name: dict(a.parameters) for a in domain.actions}
    for island in model.islands:
        _check_restorer_keeps_the_restoration_point(model, island)
        _check_persistent_needs_survive(model, island)
        needs = [(f, _needed_types(model, island, f, parameter_types)) for f in restoration_point_needs(model, island)]
        for event in model.events:
            _check_event(model, island, event, needs)


def _check_restorer_keeps_the_restoration_point(model: UseCase, island: Island) -> None:
    added = {f.predicate for a in model.actions_in(island.number) for f in a.effects.add}
    deleted = {f.predicate for a in model.actions_in(island.number) for f in a.effects.delete}
    for fact in restoration_point_needs(model, island):
        signature = model.predicates[fact.predicate]
        removed_by_restorer = signature.kind is FactKind.INTERNAL and not signature.persistent
        if not fact.negated and fact.predicate in added - deleted and removed_by_restorer:
            raise ModelError(
                model.states[island.restoration_point].where,
                f"restoration point '{island.restoration_point}' of island '{island.name}' needs "
                f"({fact.predicate} {' '.join(fact.args)}), which the island's own actions add, so restoring the "
                "island removes it and the session could never start the island again; mark "
                f"'{fact.predicate}' persistent, or let an action before the island add it",
            )


def _check_persistent_needs_survive(model: UseCase, island: Island) -> None:
    """A persistent fact the restoration point needs, which an island action deletes and none adds back."""
    island_actions = model.actions_in(island.number)
    added = {f.predicate for a in island_actions for f in a.effects.add}
    for fact in restoration_point_needs(model, island):
        signature = model.predicates[fact.predicate]
        if fact.negated or not signature.persistent or fact.predicate in added:
            continue
        deleting = next(((a, f) for a in island_actions for f in a.effects.delete if f.predicate == fact.predicate),
                        None)
        if deleting is None:
            continue
        action, deleted = deleting
        raise ModelError(
            deleted.where,
            f"'{action.name}' deletes ({' '.join([deleted.predicate, *deleted.args])}), which restoration point "
            f"'{island.restoration_point}' of island '{island.name}' needs, and it is persistent, so restoring "
            f"the island leaves it deleted and the session could never start the island again after an event; "
            f"make '{fact.predicate}' not persistent (the restorer then gives it back), or let an action of the "
            "island add it again",
        )


def after_an_event(model: UseCase, island: Island) -> str:
    """How the island recovers, in the expert's words: ``restarts``, or ``resumes turn, questions-asked``
    when the restorer leaves persistent facts or counters the island changes as the event found them."""
    changed = {f.predicate for a in model.actions_in(island.number) for f in (*a.effects.add, *a.effects.delete)}
    kept = sorted(p for p in changed if model.predicates[p].persistent)
    states = {s.id for s in model.states.values() if s.island == island.number}
    kept += sorted({loop.counter for loop in model.for_loops
                    if loop.state in states and model.functions[loop.counter].persistent})
    return f"resumes {', '.join(kept)}" if kept else "restarts"


def _needed_types(model: UseCase, island: Island, fact: Fact, parameter_types) -> list[str | None]:
    """The most specific type of each argument, as the actions leaving the restoration point type it."""
    signature = model.predicates[fact.predicate]
    types: list[str | None] = [p.type for p in signature.params]
    for action in model.actions_from(island.restoration_point):
        known = parameter_types.get(action.name, {})
        types = [known.get(arg, t) for arg, t in zip(fact.args, types)]
    return types


def _event_types(model: UseCase, event: ExogenousEvent, fact: Fact) -> list[str | None]:
    params = {f"?{p.name}": p.type for p in event.params}
    signature = model.predicates[fact.predicate]
    return [params.get(arg, p.type) for arg, p in zip(fact.args, signature.params)]


def _overlap(model: UseCase, a: list[str | None], b: list[str | None]) -> bool:
    return all(model.is_subtype(x, y) or model.is_subtype(y, x) for x, y in zip(a, b))


def _check_event(model: UseCase, island: Island, event: ExogenousEvent, needs) -> None:
    readded = {f.predicate for c in event.corrective_actions for f in c.effects.add}
    for deleted in event.deletes:
        if deleted.predicate in readded:
            continue
        deleted_types = _event_types(model, event, deleted)
        for needed, needed_types in needs:
            if needed.negated or needed.predicate != deleted.predicate:
                continue
            if _overlap(model, deleted_types, needed_types):
                raise ModelError(
                    deleted.where,
                    f"event '{event.name}' deletes ({deleted.predicate} {' '.join(deleted.args)}), which island "
                    f"'{island.name}' needs at its restoration point '{island.restoration_point}', and no corrective "
                    f"action of '{event.name}' adds it back: after '{event.name}' in that island the session could "
                    "not be recovered; add it to a corrective action's effects",
                )
