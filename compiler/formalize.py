"""The paper's formalization (sections 5 and 6): the model as a PDDL 2.1 domain.

* A state's facts become the precondition of every action leaving it; the
  action's parameters are the variables of its preconditions and effects,
  typed by the most specific type their predicates allow (Figure 6).
* With islands or exogenous events, every nominal action requires
  ``(can-continue)``; an action leaving a restoration point accepts
  ``(or (can-continue) (restore))`` instead and re-enters the nominal flow
  (Figure 8); it also requires ``(or (can-continue) (= (island-number) k))``,
  so that only its own island's restore lets the flow in there.
* For-loops compare the counter with the bound; the loop's last action
  increases the counter. While-loops test a sensed fact.
* Corrective actions add ``(restore-action)``; one restorer per island removes
  what the island added, so the flow restarts at its restoration point
  (Figure 10), and sets the island's loop counters back to 0. What the expert
  declared persistent (a fact or a counter) it leaves alone, so the flow
  resumes: the rounds already done, whose turn it was.
* An event before any island was entered (``island-number`` still 0) has
  nothing to undo: ``resume-nominal-flow`` gives back ``(can-continue)``, so
  the flow goes on from where it was, as the paper describes for a flow
  without islands.
* A model with neither islands nor events gets no flags at all.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from compiler import vocabulary
from compiler.errors import ModelError, SourceRef
from compiler.model import Action, CorrectiveAction, Fact, FactKind, Island, Signature, UseCase
from compiler.syntax import Action as PddlAction
from compiler.syntax import Atom, Compare, Condition, Domain, Effect, Fluent, Forall, Not, NumericUpdate, Or

CAN_CONTINUE = Atom(vocabulary.CAN_CONTINUE)
RESTORE = Atom(vocabulary.RESTORE)
RESTORE_ACTION = Atom(vocabulary.RESTORE_ACTION)
ISLAND_NUMBER = Fluent(vocabulary.ISLAND_NUMBER)
RESUME_NOMINAL_FLOW = vocabulary.RESUME_NOMINAL_FLOW


def restorer_name(island: Island) -> str:
    """The restorer's action name, stable so that plans and tests can refer to it."""
    return vocabulary.restorer_name(island.number)


def literal(fact: Fact) -> Atom | Not:
    atom = Atom(fact.predicate, fact.args)
    return Not(atom) if fact.negated else atom


class _ParameterTyper:
    """Collects an action's variables in order, each with its most specific type."""

    def __init__(self, model: UseCase, owner: str, where: SourceRef) -> None:
        self.model = model
        self.owner = owner
        self.where = where
        self.types: dict[str, str | None] = {}
        self.origin: dict[str, str] = {}

    def see(self, variable: str, type_: str | None, context: str) -> None:
        if not variable.startswith("?"):
            return
        if variable not in self.types:
            self.types[variable], self.origin[variable] = type_, context
            return
        known = self.types[variable]
        if self.model.is_subtype(type_, known):
            self.types[variable], self.origin[variable] = type_, context
        elif not self.model.is_subtype(known, type_):
            raise ModelError(
                self.where,
                f"in '{self.owner}', {variable} is a {known} in ({self.origin[variable]} ...) but a {type_} in "
                f"({context} ...); use two variables or fix the predicate types",
            )

    def see_condition(self, condition: Condition | Effect) -> None:
        if isinstance(condition, (Atom, Not)):
            atom = condition.atom if isinstance(condition, Not) else condition
            signature = self.model.predicates.get(atom.predicate)
            if signature is not None:
                for arg, param in zip(atom.args, signature.params):
                    self.see(arg, param.type, atom.predicate)
        elif isinstance(condition, Or):
            for part in condition.parts:
                self.see_condition(part)
        elif isinstance(condition, Compare):
            self.see_fluent(condition.left)
            if isinstance(condition.right, Fluent):
                self.see_fluent(condition.right)
        elif isinstance(condition, NumericUpdate):
            self.see_fluent(condition.fluent)

    def see_fluent(self, fluent: Fluent) -> None:
        signature = self.model.functions.get(fluent.function)
        if signature is not None:
            for arg, param in zip(fluent.args, signature.params):
                self.see(arg, param.type, fluent.function)

    def parameters(self) -> list[tuple[str, str | None]]:
        return list(self.types.items())


def _typed(model: UseCase, action: PddlAction, where: SourceRef) -> PddlAction:
    typer = _ParameterTyper(model, action.name, where)
    for item in (*action.preconditions, *action.effects):
        typer.see_condition(item)
    action.parameters = typer.parameters()
    return action


def _effects(action: Action | CorrectiveAction) -> list[Effect]:
    effects: list[Effect] = [Atom(f.predicate, f.args) for f in action.effects.add]
    effects += [Not(Atom(f.predicate, f.args)) for f in action.effects.delete]
    effects += [NumericUpdate(n.op, Fluent(n.function, n.args), n.value) for n in action.effects.numeric]
    return effects


class Formalizer:
    """Builds the numeric (PDDL 2.1) domain of one use case."""

    def __init__(self, model: UseCase) -> None:
        self.model = model
        self.restoration_points = {i.restoration_point: i for i in model.islands}

    def domain(self) -> Domain:
        model = self.model
        actions = [self.nominal_action(a) for a in model.actions]
        actions += [self.corrective_action(c) for e in model.events for c in e.corrective_actions]
        actions += [self.restorer(i) for i in model.islands]
        if model.events:
            actions.append(self.resume_before_islands())
        return Domain(
            name=model.name,
            requirements=_requirements(model, actions),
            types=[(t.name, t.parent or "object") for t in model.types],
            constants=[],
            predicates=self.predicates(),
            functions=self.functions(),
            actions=actions,
        )

    def predicates(self) -> list[tuple[str, list[tuple[str, str | None]]]]:
        declared = [
            (s.name, [(f"?{p.name}", p.type) for p in s.params]) for s in self.model.predicates.values()
        ]
        if self.model.has_recovery:
            declared += [(flag.predicate, []) for flag in (CAN_CONTINUE, RESTORE, RESTORE_ACTION)]
        return declared

    def functions(self) -> list[tuple[str, list[tuple[str, str | None]]]]:
        declared = [(s.name, [(f"?{p.name}", p.type) for p in s.params]) for s in self.model.functions.values()]
        if self.model.has_recovery:
            declared.append((ISLAND_NUMBER.function, []))
        return declared

    def nominal_action(self, action: Action) -> PddlAction:
        state = self.model.states[action.source]
        pddl = PddlAction(action.name, [])
        for fact in state.facts:
            pddl.add_precondition(literal(fact))
        enabling = action.enabling or state.enabling
        if enabling is not None:
            pddl.add_precondition(literal(enabling))
        self.add_loop_conditions(action, pddl)
        for effect in _effects(action):
            pddl.add_effect(effect)
        self.add_loop_increment(action, pddl)
        if self.model.has_recovery:
            self.add_flow_flags(action, pddl)
        return _typed(self.model, pddl, action.where)

    def add_loop_conditions(self, action: Action, pddl: PddlAction) -> None:
        for loop in self.model.for_loops:
            if loop.state != action.source:
                continue
            op = "=" if action.name == loop.exit else "<"
            pddl.add_precondition(Compare(op, Fluent(loop.counter, loop.counter_args), Fluent(loop.bound, loop.bound_args)))
        for while_loop in self.model.while_loops:
            if while_loop.state == action.source:
                until = Atom(while_loop.until.predicate, while_loop.until.args)
                pddl.add_precondition(until if action.name == while_loop.exit else Not(until))

    def add_loop_increment(self, action: Action, pddl: PddlAction) -> None:
        for loop in self.model.for_loops:
            if loop.last == action.name:
                pddl.add_effect(NumericUpdate("increase", Fluent(loop.counter, loop.counter_args), 1))

    def add_flow_flags(self, action: Action, pddl: PddlAction) -> None:
        island = self.restoration_points.get(action.source)
        if island is None:
            pddl.preconditions.append(CAN_CONTINUE)
            if self.leaves_islands(action):  # a closing phase: nothing to restart, the flow resumes there
                pddl.add_effect(NumericUpdate("assign", ISLAND_NUMBER, 0))
            return
        pddl.preconditions.append(Or((CAN_CONTINUE, RESTORE)))
        # ... and a restore is this island's: with both, (or can-continue (and restore (= island-number k))).
        # Without it, a restore of island 2 let the session re-enter island 1 at its restoration point
        # (the patient greeted again mid-exercise), a shortcut to (can-continue).
        pddl.preconditions.append(Or((CAN_CONTINUE, Compare("=", ISLAND_NUMBER, island.number))))
        pddl.add_effect(CAN_CONTINUE)
        pddl.add_effect(Not(RESTORE))
        entered = 0 if self.leaves_islands(action) else island.number  # straight out: a closing phase
        pddl.add_effect(NumericUpdate("assign", ISLAND_NUMBER, entered))

    def leaves_islands(self, action: Action) -> bool:
        """An action from a state inside an island to a state outside every island."""
        source = self.model.states[action.source]
        target = self.model.states.get(action.target) if action.target else None
        return source.island is not None and target is not None and target.island is None

    def corrective_action(self, corrective: CorrectiveAction) -> PddlAction:
        pddl = PddlAction(corrective.name, [])
        for fact in corrective.preconditions:
            pddl.add_precondition(literal(fact))
        for effect in _effects(corrective):
            pddl.add_effect(effect)
        pddl.add_effect(RESTORE_ACTION)
        return _typed(self.model, pddl, corrective.where)

    def restorer(self, island: Island) -> PddlAction:
        """Restart the island for every object: no parameters, so the planner cannot pick one binding.

        It deletes every instance of the internal, non-persistent facts the island's actions add,
        gives back every instance of what the restoration point needs that the island's actions
        delete, and sets the island's loop counters back to 0. Persistent facts and counters are left
        alone: that is how a model resumes (whose turn it was, the rounds done) instead of restarting.
        """
        pddl = PddlAction(restorer_name(island), [])
        pddl.add_precondition(RESTORE_ACTION)
        pddl.add_precondition(Compare("=", ISLAND_NUMBER, island.number))
        for signature in self.island_additions(island):
            pddl.add_effect(_every(signature, Not))
        for signature in self.taken_from_restoration_point(island):
            pddl.add_effect(_every(signature, lambda atom: atom))
        for loop in self.model.for_loops:
            counter = self.model.functions[loop.counter]
            if self.model.states[loop.state].island == island.number and not counter.persistent:
                pddl.add_effect(_every(counter, lambda fluent: NumericUpdate("assign", fluent, 0), numeric=True))
        pddl.add_effect(RESTORE)
        pddl.add_effect(Not(RESTORE_ACTION))
        return pddl

    def resume_before_islands(self) -> PddlAction:
        """The island-0 case the paper leaves open: an event before the first restoration point."""
        pddl = PddlAction(RESUME_NOMINAL_FLOW, [])
        pddl.add_precondition(RESTORE_ACTION)
        pddl.add_precondition(Compare("=", ISLAND_NUMBER, 0))
        pddl.add_effect(CAN_CONTINUE)
        pddl.add_effect(Not(RESTORE_ACTION))
        return pddl

    def island_additions(self, island: Island) -> list[Signature]:
        """Internal, non-persistent predicates the island's actions add (sensed ones are re-sensed),
        less those the restorer gives back to the restoration point."""
        given_back = {s.name for s in self.taken_from_restoration_point(island)}
        found: dict[str, Signature] = {}
        for action in self.model.actions_in(island.number):
            for fact in action.effects.add:
                signature = self.model.predicates[fact.predicate]
                if signature.kind is FactKind.INTERNAL and not signature.persistent and signature.name not in given_back:
                    found.setdefault(signature.name, signature)
        return list(found.values())

    def taken_from_restoration_point(self, island: Island) -> list[Signature]:
        """Internal, non-persistent predicates the restoration point needs that the island's own actions
        delete. A persistent one is left as the event found it: given back to every object, a turn held by
        one person would go to all of them and the planner would pick anyone."""
        deleted = {f.predicate for a in self.model.actions_in(island.number) for f in a.effects.delete}
        found: dict[str, Signature] = {}
        for fact in restoration_point_needs(self.model, island):
            signature = self.model.predicates[fact.predicate]
            if (not fact.negated and fact.predicate in deleted and signature.kind is FactKind.INTERNAL
                    and not signature.persistent):
                found.setdefault(signature.name, signature)
        return list(found.values())


def restoration_point_needs(model: UseCase, island: Island) -> list[Fact]:
    """The facts an action leaving the restoration point requires: the state's and the enabling ones."""
    state = model.states[island.restoration_point]
    needs = list(state.facts)
    for enabling in (state.enabling, *(a.enabling for a in model.actions_from(state.id))):
        if enabling is not None and enabling not in needs:
            needs.append(enabling)
    return needs


def _every(signature: Signature, make: Callable[[Any], Atom | Not | NumericUpdate], numeric: bool = False) -> Effect:
    """``make`` applied to every instance of a predicate (or function): a forall over its parameters."""
    variables = tuple((f"?{p.name}", p.type) for p in signature.params)
    names = tuple(v for v, _ in variables)
    inner = make(Fluent(signature.name, names) if numeric else Atom(signature.name, names))
    return Forall(variables, inner) if variables else inner


def _walk(conditions: Iterable[Condition | Effect]) -> Iterable[Condition | Effect]:
    for condition in conditions:
        yield condition
        if isinstance(condition, Or):
            yield from _walk(condition.parts)


def _requirements(model: UseCase, actions: list[PddlAction]) -> list[str]:
    requirements = [":strips"]
    if model.typed:
        requirements.append(":typing")
    preconditions = list(_walk(c for a in actions for c in a.preconditions))
    if any(isinstance(c, Not) for c in preconditions):
        requirements.append(":negative-preconditions")
    if any(isinstance(c, Or) for c in preconditions):
        requirements.append(":disjunctive-preconditions")
    if any(isinstance(e, Forall) for a in actions for e in a.effects):
        requirements.append(":conditional-effects")  # universally quantified effects (the restorers)
    if model.functions or model.has_recovery:
        requirements.append(":fluents")
    return requirements
