"""Semantic checks a schema cannot express, run before anything is emitted.

Each check raises :class:`ModelError` at the element that is wrong, with a
sentence that says how to fix it. The first error stops compilation: the
expert fixes one thing at a time and nothing half-valid is written. What the
model might mean after all (a variable used once, an event that changes a fact
the robot cannot see) is returned as a :class:`ModelWarning` instead.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import NoReturn

from compiler.errors import ModelError, ModelWarning, SourceRef, did_you_mean
from compiler.model import Action, CorrectiveAction, Effects, Fact, FactKind, Island, Signature, UseCase
from compiler.names import check_names
from compiler.problems import loop_counters
from compiler.slips import slips


def check(model: UseCase) -> list[ModelWarning]:
    """Run every check in the order an expert would fix the mistakes; return the warnings."""
    _check_types(model)
    _check_signatures(model)
    check_names(model)
    _check_workflow_facts(model)
    _check_actions(model)
    _check_islands(model)
    _check_reachability(model)
    _check_loops(model)
    _check_events(model)
    for problem in model.problems:
        _check_problem(model, problem)
    return slips(model)


def _fail(where: SourceRef, message: str) -> NoReturn:
    raise ModelError(where, message)


def _check_types(model: UseCase) -> None:
    seen: dict[str, int] = {}
    for decl in model.types:
        if decl.name in seen:
            _fail(decl.where, f"type '{decl.name}' is declared twice (first at line {seen[decl.name]}); keep one")
        seen[decl.name] = decl.where.line
    for decl in model.types:
        if decl.parent and decl.parent != "object" and decl.parent not in seen:
            _fail(decl.where, f"type '{decl.name}' has undefined parent type '{decl.parent}'; declare it first")
        _check_no_type_cycle(model, decl.name, decl.where)


def _check_no_type_cycle(model: UseCase, name: str, where: SourceRef) -> None:
    seen = {name}
    parent = model.type_parents.get(name)
    while parent:
        if parent in seen:
            _fail(where, f"type '{name}' is its own ancestor; break the cycle in the parent types")
        seen.add(parent)
        parent = model.type_parents.get(parent)


def _known_type(model: UseCase, type_: str | None) -> bool:
    return type_ is None or type_ == "object" or type_ in model.type_parents


def _check_signatures(model: UseCase) -> None:
    for signature in (*model.predicates.values(), *model.functions.values()):
        if signature.persistent and signature.kind is not FactKind.INTERNAL:
            _fail(
                signature.where,
                f"'{signature.name}' is {signature.kind.value}, and only internal facts can be persistent "
                f"({'the sensors say whether it holds' if signature.kind is FactKind.SENSED else 'it never changes'}); "
                "remove persistent=\"true\" or make it internal",
            )
        for param in signature.params:
            if not _known_type(model, param.type):
                _fail(signature.where, f"'{signature.name}' uses undefined type '{param.type}'{_near_type(model, param.type)}; "
                                       "declare it in <types>")
    clash = set(model.predicates) & set(model.functions)
    if clash:
        name = sorted(clash)[0]
        _fail(model.functions[name].where, f"'{name}' is both a predicate and a function; rename one")


def _check_fact(model: UseCase, fact: Fact, *, variables: bool) -> Signature:
    signature = model.predicates.get(fact.predicate)
    if signature is None:
        _fail(fact.where, f"undefined predicate '{fact.predicate}'{did_you_mean(fact.predicate, model.predicates)}; "
                         "declare it in <predicates>")
    _check_arity(signature, fact.args, fact.where)
    if variables:
        for arg in fact.args:
            if not arg.startswith("?"):
                _fail(fact.where, f"'{arg}' in ({fact.predicate} ...) must be a variable like ?{arg}: the model "
                                  "speaks of any objects, and each problem says which ones (name the object there)")
    return signature


def _check_arity(signature: Signature, args: tuple[str, ...], where: SourceRef) -> None:
    if len(args) != signature.arity:
        expected = " ".join(f"?{p.name}" for p in signature.params)
        _fail(
            where,
            f"'{signature.name}' takes {signature.arity} argument(s) ({signature.name} {expected}), "
            f"got {len(args)}; fix the args",
        )


def _near_type(model: UseCase, name: str | None) -> str:
    return did_you_mean(name or "", [t.name for t in model.types])


def _check_function(model: UseCase, name: str, args: tuple[str, ...], where: SourceRef) -> Signature:
    signature = model.functions.get(name)
    if signature is None:
        _fail(where, f"undefined function '{name}'{did_you_mean(name, model.functions)}; declare it in <functions>")
    _check_arity(signature, args, where)
    return signature


def _domain_facts(model: UseCase) -> Iterator[Fact]:
    for state in model.states.values():
        yield from state.facts
        if state.enabling:
            yield state.enabling
    for action in model.actions:
        if action.enabling:
            yield action.enabling
    for loop in model.while_loops:
        yield loop.until
    for event in model.events:
        for corrective in event.corrective_actions:
            yield from corrective.preconditions


def _check_workflow_facts(model: UseCase) -> None:
    for fact in _domain_facts(model):
        _check_fact(model, fact, variables=True)


def _check_effects(model: UseCase, owner: str, effects: Effects) -> None:
    for fact in (*effects.add, *effects.delete):
        signature = _check_fact(model, fact, variables=True)
        if signature.kind is FactKind.STATIC:
            _fail(fact.where, f"'{owner}' changes static predicate '{fact.predicate}'; mark it sensed or internal")
    for update in effects.numeric:
        signature = _check_function(model, update.function, update.args, update.where)
        if signature.kind is FactKind.STATIC:
            _fail(update.where, f"'{owner}' changes static function '{update.function}'; mark it internal")


def _check_actions(model: UseCase) -> None:
    names: dict[str, int] = {}
    corrective: list[Action | CorrectiveAction] = [c for e in model.events for c in e.corrective_actions]
    for action in (*model.actions, *corrective):
        if action.name in names:
            _fail(action.where, f"action '{action.name}' is defined twice (first at line {names[action.name]}); rename one")
        names[action.name] = action.where.line
        _check_effects(model, action.name, action.effects)
    for action in model.actions:
        for end, label in ((action.source, "from"), (action.target, "to")):
            if end is not None and end not in model.states:
                _fail(action.where, f"action '{action.name}' {label}='{end}' names no state{did_you_mean(end, model.states)}; "
                                      f"define <state id='{end}'>")


def _check_islands(model: UseCase) -> None:
    for island in model.islands:
        point = model.states.get(island.restoration_point)
        if point is None:
            _fail(island.where, f"restoration point '{island.restoration_point}' of island '{island.name}' names no "
                                f"state{did_you_mean(island.restoration_point, _island_states(model, island))}; "
                                "name one of the island's states")
        if point.island != island.number:
            other = next((i.name for i in model.islands if i.number == point.island), None)
            lies = f"it is in island '{other}'" if other else "it is outside every island"
            own = ", ".join(_island_states(model, island)) or "none yet"
            _fail(
                island.where,
                f"restoration point '{island.restoration_point}' of island '{island.name}' must be a state "
                f"inside that island, and {lies}; move it into the island or name one of the island's states ({own})",
            )
        if not model.actions_from(island.restoration_point):
            _fail(island.where, f"no action leaves restoration point '{island.restoration_point}'; add one")


def _island_states(model: UseCase, island: Island) -> list[str]:
    return [name for name, state in model.states.items() if state.island == island.number]


def _check_reachability(model: UseCase) -> None:
    if model.start is None:
        return
    if model.start not in model.states:
        _fail(model.start_where or model.where,
              f"workflow start='{model.start}' names no state{did_you_mean(model.start, model.states)}; define it")
    reached = {model.start}
    frontier = [model.start]
    while frontier:
        here = frontier.pop()
        for action in model.actions_from(here):
            if action.target and action.target not in reached:
                reached.add(action.target)
                frontier.append(action.target)
    for state in model.states.values():
        if state.id not in reached and state.enabling is None:
            _fail(
                state.where,
                f"no action reaches state '{state.id}' from start '{model.start}'; connect it or remove it",
            )


def _check_loops(model: UseCase) -> None:
    for loop in model.for_loops:
        _check_loop_state(model, loop.state, loop.exit, loop.where)
        counter = _check_function(model, loop.counter, loop.counter_args, loop.where)
        if counter.kind is not FactKind.INTERNAL:
            _fail(loop.where, f"for-loop counter '{loop.counter}' must be an internal function; declare it kind=\"internal\"")
        if loop.bound == loop.counter:
            _fail(loop.where, f"the for-loop at state '{loop.state}' counts '{loop.counter}' up to itself, so it "
                  "would run no round; give a static function as bound, e.g. bound=\"rounds\"")
        bound = _check_function(model, loop.bound, loop.bound_args, loop.where)
        if bound.kind is not FactKind.STATIC:
            _fail(loop.where, f"for-loop bound '{loop.bound}' must be a static function (how many rounds, given in "
                  f"the problem); '{loop.bound}' is {bound.kind.value}: declare it kind=\"static\"")
        last = model.action(loop.last)
        if last is None or last.target != loop.state:
            _fail(loop.where, f"last='{loop.last}' must be an action that returns to loop state '{loop.state}'")
    for while_loop in model.while_loops:
        _check_loop_state(model, while_loop.state, while_loop.exit, while_loop.where)
        if model.predicates[while_loop.until.predicate].kind is not FactKind.SENSED:
            _fail(while_loop.where, f"while-loop condition '{while_loop.until.predicate}' must be a sensed predicate; "
                  "declare it kind=\"sensed\"")
        _check_until_reachable(model, while_loop)


def _check_until_reachable(model: UseCase, loop) -> None:
    """The plan leaves a while-loop only once some action makes its condition true (the sensors confirm it)."""
    predicate = loop.until.predicate
    if predicate in set(_produced_predicates(model)):
        return
    if any(f.predicate == predicate for p in model.problems for f in p.init_facts):
        return
    _fail(
        loop.where,
        f"the while-loop at state '{loop.state}' waits for ({predicate} {' '.join(loop.until.args)}), but no action "
        f"adds '{predicate}' and no problem starts with it, so the plan could never leave the loop; add it to the "
        "effects of the action after which it should hold (the sensors then confirm or deny it)",
    )


def _check_loop_state(model: UseCase, state: str, exit_name: str, where: SourceRef) -> None:
    if state not in model.states:
        _fail(where, f"loop state '{state}' names no state{did_you_mean(state, model.states)}; define it")
    leaving = model.actions_from(state)
    exit_action = model.action(exit_name)
    if exit_action is None or exit_action.source != state or exit_action.target == state:
        exits = (a.name for a in leaving if a.target != state)
        unknown = "" if exit_action else f"; no action is named '{exit_name}'{did_you_mean(exit_name, exits)}"
        _fail(where, f"the loop at state '{state}' has no exit: exit='{exit_name}' must be an action leaving it{unknown}")
    if len(leaving) < 2:
        _fail(where, f"the loop at state '{state}' has no body: add an action besides '{exit_name}' leaving it")


def _check_events(model: UseCase) -> None:
    for event in model.events:
        if not model.islands:
            _fail(
                event.where,
                f"event '{event.name}' has no way back to an island: put the nominal flow in an <island> "
                "with a restoration point",
            )
        params = {f"?{p.name}" for p in event.params}
        for param in event.params:
            if not _known_type(model, param.type):
                _fail(event.where, f"event '{event.name}' uses undefined type '{param.type}'"
                                  f"{_near_type(model, param.type)}; declare it in <types>")
        for fact in (*event.adds, *event.deletes):
            _check_fact(model, fact, variables=True)
        if not any(model.predicates[f.predicate].kind is FactKind.SENSED for f in event.adds):
            _fail(
                event.where,
                f"event '{event.name}' adds no sensed fact, so monitoring could never notice it: the robot reports "
                "sensed facts only; add the sensed fact that tells it happened (like (patient-left ?p))",
            )
        for fact in event.adds:
            unbound = [a for a in fact.args if a not in params]
            if unbound:
                _fail(fact.where, f"event '{event.name}' adds a fact with {unbound[0]}, which is not one of its <param>s; "
                                  f"add <param name='{unbound[0][1:]}'>")


def _check_problem(model: UseCase, problem) -> None:
    objects: dict[str, str | None] = {}
    for obj in problem.objects:
        if obj.name in objects:
            _fail(obj.where, f"object '{obj.name}' is declared twice in problem '{problem.name}'")
        if not _known_type(model, obj.type):
            _fail(obj.where, f"object '{obj.name}' has undefined type '{obj.type}'{_near_type(model, obj.type)}; "
                             "declare it in <types>")
        objects[obj.name] = obj.type
    for fact in (*problem.init_facts, *problem.goals):
        signature = _check_fact(model, fact, variables=False)
        _check_objects(model, signature, fact.args, objects, fact.where)
    for value in problem.init_values:
        signature = _check_function(model, value.function, value.args, value.where)
        _check_objects(model, signature, value.args, objects, value.where)
    _check_values_given(model, problem)
    _check_goals_producible(model, problem)


def _check_values_given(model: UseCase, problem) -> None:
    """Every number the model declares has a value in the problem, for each of its objects (loop
    counters start at 0): monitoring and the robot simulate the session action by action, and a
    number without a value would stop them at the start (a plan could not use it either)."""
    given = {(v.function, v.args) for v in problem.init_values}
    counters = loop_counters(model)
    missing = [(name, args) for name, signature in model.functions.items() if name not in counters
               for args in model.ground_args(signature, problem) if (name, args) not in given]
    if missing:
        name, args = missing[0]
        more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
        arguments = f' args="{" ".join(args)}"' if args else ""
        untyped = "" if model.typed or not args else " (in a model without <types>, any object can be its argument)"
        _fail(problem.where, f"problem '{problem.name}' gives no value to ({' '.join((name, *args))}){more}{untyped}, and "
                             f"every function needs one in each problem (only loop counters start at 0); add "
                             f'<value function="{name}"{arguments} value="..."/> to its <init>')


def _check_objects(model, signature: Signature, args, objects, where: SourceRef) -> None:
    for arg, param in zip(args, signature.params):
        if arg not in objects:
            _fail(where, f"'{arg}' is not an object of the problem{did_you_mean(arg, objects)}; add <object name='{arg}'>")
        if not model.is_subtype(objects[arg], param.type):
            _fail(where, f"'{arg}' is a {objects[arg]}, but '{signature.name}' expects a {param.type} there")


def _produced_predicates(model: UseCase) -> Iterable[str]:
    corrective: list[Action | CorrectiveAction] = [c for e in model.events for c in e.corrective_actions]
    for action in (*model.actions, *corrective):
        yield from (f.predicate for f in action.effects.add)


def _check_goals_producible(model: UseCase, problem) -> None:
    produced = set(_produced_predicates(model))
    initial = {(f.predicate, f.args) for f in problem.init_facts}
    for goal in problem.goals:
        if goal.negated or goal.predicate in produced or (goal.predicate, goal.args) in initial:
            continue
        _fail(
            goal.where,
            f"no state can produce goal ({goal.predicate} {' '.join(goal.args)}): no action adds "
            f"'{goal.predicate}' and the initial state lacks it; add an action that adds it or put it in <init>",
        )
