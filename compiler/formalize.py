"""The paper's formalization (sections 5 and 6): the model as a PDDL 2.1 domain.

* A state's facts become the precondition of every action leaving it; the
  action's parameters are the variables of its preconditions and effects,
  typed by the most specific type their predicates allow (Figure 6).
* With islands or exogenous events, every nominal action requires
  ``(can-continue)``; an action leaving a restoration point accepts
  ``(or (can-continue) (restore))`` instead and re-enters the nominal flow
  (Figure 8).
* For-loops compare the counter with the bound; the loop's last action
  increases the counter. While-loops test a sensed fact.
* Corrective actions add ``(restore-action)``; one restorer per island removes
  what the island added, so the flow restarts at its restoration point
  (Figure 10), and sets the island's loop counters back to 0 — unless the
  expert declared a counter persistent, to keep the rounds already done.
* An event before any island was entered (``island-number`` still 0) has
  nothing to undo: ``resume-nominal-flow`` gives back ``(can-continue)``, so
  the flow goes on from where it was, as the paper describes for a flow
  without islands.
* A model with neither islands nor events gets no flags at all.
"""

from __future__ import annotations

from collections.abc import Iterable

from compiler.errors import ModelError, SourceRef
from compiler.model import Action, CorrectiveAction, Fact, FactKind, Island, UseCase
from compiler.syntax import Atom, Compare, Condition, Domain, Effect, Fluent, Not, NumericUpdate, Or
from compiler.syntax import Action as PddlAction

CAN_CONTINUE = Atom("can-continue")
RESTORE = Atom("restore")
RESTORE_ACTION = Atom("restore-action")
ISLAND_NUMBER = Fluent("island-number")

#: Recovery before any island was entered: nothing to undo, the flow resumes where it stopped.
RESUME_NOMINAL_FLOW = "resume-nominal-flow"


def restorer_name(island: Island) -> str:
    """The restorer's action name, stable so that plans and tests can refer to it."""
    return f"restore-island-{island.number}"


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
        for loop in self.model.while_loops:
            if loop.state == action.source:
                until = Atom(loop.until.predicate, loop.until.args)
                pddl.add_precondition(until if action.name == loop.exit else Not(until))

    def add_loop_increment(self, action: Action, pddl: PddlAction) -> None:
        for loop in self.model.for_loops:
            if loop.last == action.name:
                pddl.add_effect(NumericUpdate("increase", Fluent(loop.counter, loop.counter_args), 1))

    def add_flow_flags(self, action: Action, pddl: PddlAction) -> None:
        island = self.restoration_points.get(action.source)
        if island is None:
            pddl.preconditions.append(CAN_CONTINUE)
            return
        pddl.preconditions.append(Or((CAN_CONTINUE, RESTORE)))
        pddl.add_effect(CAN_CONTINUE)
        pddl.add_effect(Not(RESTORE))
        pddl.add_effect(NumericUpdate("assign", ISLAND_NUMBER, island.number))

    def corrective_action(self, corrective: CorrectiveAction) -> PddlAction:
        pddl = PddlAction(corrective.name, [])
        for fact in corrective.preconditions:
            pddl.add_precondition(literal(fact))
        for effect in _effects(corrective):
            pddl.add_effect(effect)
        pddl.add_effect(RESTORE_ACTION)
        return _typed(self.model, pddl, corrective.where)

    def restorer(self, island: Island) -> PddlAction:
        pddl = PddlAction(restorer_name(island), [])
        pddl.add_precondition(RESTORE_ACTION)
        pddl.add_precondition(Compare("=", ISLAND_NUMBER, island.number))
        for atom in _rename_apart(self.model, self.island_additions(island)):
            pddl.add_effect(Not(atom))
        for loop in self.model.for_loops:
            counter = self.model.functions[loop.counter]
            if self.model.states[loop.state].island == island.number and not counter.persistent:
                pddl.add_effect(NumericUpdate("assign", Fluent(loop.counter, loop.counter_args), 0))
        pddl.add_effect(RESTORE)
        pddl.add_effect(Not(RESTORE_ACTION))
        return _typed(self.model, pddl, island.where)

    def resume_before_islands(self) -> PddlAction:
        """The island-0 case the paper leaves open: an event before the first restoration point."""
        pddl = PddlAction(RESUME_NOMINAL_FLOW, [])
        pddl.add_precondition(RESTORE_ACTION)
        pddl.add_precondition(Compare("=", ISLAND_NUMBER, 0))
        pddl.add_effect(CAN_CONTINUE)
        pddl.add_effect(Not(RESTORE_ACTION))
        return pddl

    def island_additions(self, island: Island) -> list[Atom]:
        """Internal, non-persistent facts the island's actions add (sensed ones are re-sensed)."""
        atoms: list[Atom] = []
        for action in self.model.actions_in(island.number):
            for fact in action.effects.add:
                signature = self.model.predicates[fact.predicate]
                if signature.kind is FactKind.INTERNAL and not signature.persistent:
                    atom = Atom(fact.predicate, fact.args)
                    if atom not in atoms:
                        atoms.append(atom)
        return atoms


def _rename_apart(model: UseCase, atoms: Iterable[Atom]) -> list[Atom]:
    """Give a variable a new name where two actions used it with unrelated types."""
    types: dict[str, str | None] = {}
    renamed: list[Atom] = []
    for atom in atoms:
        signature = model.predicates[atom.predicate]
        args = []
        for arg, param in zip(atom.args, signature.params):
            name = arg
            suffix = 2
            while name in types and not (
                model.is_subtype(param.type, types[name]) or model.is_subtype(types[name], param.type)
            ):
                name, suffix = f"{arg}{suffix}", suffix + 1
            types.setdefault(name, param.type)
            args.append(name)
        candidate = Atom(atom.predicate, tuple(args))
        if candidate not in renamed:
            renamed.append(candidate)
    return renamed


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
    if model.functions or model.has_recovery:
        requirements.append(":fluents")
    return requirements
