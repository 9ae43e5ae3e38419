"""The classical target: the same use case without numeric fluents.

Fast Downward and other classical planners do not take PDDL 2.1 fluents, so
this target rewrites the numeric formalization:

* every function ``(f ?x)`` becomes a predicate ``(f ?x ?n - count)`` whose
  last argument is a bounded counter object ``n0 … nK``;
* ``(< (c) (b ?e))`` becomes ``(c ?c-value) (b ?e ?b-value) (less ?c-value ?b-value)``,
  ``(= (c) (b ?e))`` shares one value variable, and ``(increase (c) 1)`` moves
  the counter along ``(next ?n ?m)``;
* the island number becomes one flag per island, ``(in-island-k)``, with
  ``(in-island-0)`` for "no island entered yet".
"""

from __future__ import annotations

from dataclasses import replace

from compiler.errors import ModelError
from compiler.formalize import ISLAND_NUMBER
from compiler.model import Action as ModelAction
from compiler.model import CorrectiveAction, UseCase
from compiler.syntax import Action, Atom, Compare, Condition, Domain, Effect, Fluent, Forall, Not, NumericUpdate, Or, Problem

COUNT = "count"

#: The largest counter value the classical target encodes: it writes one object per value and
#: a ``(less ?n ?m)`` fact per pair, so a bound of K costs about K*K/2 facts.
MAX_COUNT = 200
#: Counter values written beyond the largest a problem or an action gives: a recovery may do a
#: counted step again (an event in a loop's last round repeats its question), and a counter with no
#: next value is a dead end the numeric target does not have. A counter at the last one has run out,
#: and decision support says so (:func:`pelea_py.core.counters.exhausted_counters`).
RECOVERY_HEADROOM = 10


def island_flag(number: int) -> Atom:
    return Atom(f"in-island-{number}")


def count_object(value: float) -> str:
    return f"n{int(value)}"


def check_classical(model: UseCase) -> None:
    """Reject numeric content that has no bounded-counter encoding."""
    if model.functions and not model.typed:
        first = next(iter(model.functions.values()))
        raise ModelError(
            first.where,
            f"the classical target writes the values of '{first.name}' as objects n0, n1, …, and in an untyped "
            "model an action could take one of them for any of its parameters; declare <types>, or use "
            "--target numeric",
        )
    corrective: list[ModelAction | CorrectiveAction] = [c for e in model.events for c in e.corrective_actions]
    for action in (*model.actions, *corrective):
        for update in action.effects.numeric:
            if update.op == "decrease" or not float(update.value).is_integer() or update.value < 0:
                raise ModelError(
                    update.where,
                    f"the classical target encodes counters only: {update.op} of '{update.function}' by "
                    f"{update.value:g} has no encoding; use increase by 1 or assign a whole number, or "
                    "--target numeric",
                )
            if update.op == "increase" and update.value != 1:
                raise ModelError(update.where, "the classical target increases counters by 1 only; use --target numeric")
            if update.op == "assign" and update.value > MAX_COUNT:
                raise _too_large(update.where, update.function, update.value)
    for problem in model.problems:
        for value in problem.init_values:
            if not float(value.value).is_integer() or value.value < 0:
                raise ModelError(
                    value.where,
                    f"the classical target needs whole, non-negative values; '{value.function}' is {value.value:g}",
                )
            if value.value > MAX_COUNT:
                raise _too_large(value.where, value.function, value.value)


def _too_large(where, function: str, value: float) -> ModelError:
    return ModelError(
        where,
        f"'{function}' is {value:g}, more than the classical target's limit of {MAX_COUNT} (it writes one object "
        "per counter value and a fact per pair of values); use a smaller number or --target numeric",
    )


class _ActionRewriter:
    """Rewrites one action's numeric conditions and effects into counter facts."""

    def __init__(self, action: Action, islands: list[int], constants: set[str]) -> None:
        self.source = action
        self.islands = islands
        self.constants = constants
        self.result = Action(action.name, list(action.parameters))
        self.bound: dict[Fluent, str] = {}

    def rewrite(self) -> Action:
        for condition in self.source.preconditions:
            self.condition(condition)
        for effect in self.source.effects:
            self.effect(effect)
        return self.result

    def value_of(self, fluent: Fluent) -> str:
        """The variable holding ``fluent``'s counter value, bound by a precondition."""
        if fluent not in self.bound:
            variable = f"?{fluent.function}-value"
            while any(variable == v for v in self.bound.values()):
                variable += "-2"
            self.bound[fluent] = variable
            self.result.add_parameter(variable, COUNT)
            self.result.add_precondition(Atom(fluent.function, (*fluent.args, variable)))
        return self.bound[fluent]

    def condition(self, condition: Condition) -> None:
        if isinstance(condition, Or):
            self.result.add_precondition(Or(tuple(self.island_test(part) for part in condition.parts)))
        elif not isinstance(condition, Compare):
            self.result.add_precondition(condition)
        elif condition.left == ISLAND_NUMBER:
            assert not isinstance(condition.right, Fluent)  # formalize compares the island number to a number only
            self.result.add_precondition(island_flag(int(condition.right)))
        elif isinstance(condition.right, Fluent):
            left = self.value_of(condition.left)
            if condition.op == "=":
                self.result.add_precondition(Atom(condition.right.function, (*condition.right.args, left)))
            else:
                self.result.add_precondition(Atom("less", (left, self.value_of(condition.right))))
        else:
            self.result.add_precondition(Atom(condition.left.function, (*condition.left.args, count_object(condition.right))))

    def island_test(self, part: Condition) -> Condition:
        """A part of a disjunction: an island-number test becomes its flag (formalize puts no other
        numeric test in one)."""
        if isinstance(part, Compare) and part.left == ISLAND_NUMBER and not isinstance(part.right, Fluent):
            return island_flag(int(part.right))
        return part

    def effect(self, effect: Effect) -> None:
        if isinstance(effect, Forall) and isinstance(effect.effect, NumericUpdate):
            self.assign_every(effect.variables, effect.effect)
        elif not isinstance(effect, NumericUpdate):
            self.result.add_effect(effect)
        elif effect.fluent == ISLAND_NUMBER:
            for number in self.islands:
                flag = island_flag(number)
                self.result.add_effect(flag if number == int(effect.value) else Not(flag))
        elif effect.op == "increase":
            current = self.value_of(effect.fluent)
            following = f"{current}-next"
            self.result.add_parameter(following, COUNT)
            self.result.add_precondition(Atom("next", (current, following)))
            self.move(effect.fluent, current, following)
        else:
            self.assign_every((), effect)

    def assign_every(self, variables: tuple[tuple[str, str | None], ...], update: NumericUpdate) -> None:
        """``(assign (f ?x) K)``: every value of ``f`` deleted, then ``nK`` added.

        No precondition binds the old value, so a restorer keeps no parameter; PDDL applies the
        deletes before the adds, so ``nK`` holds afterwards even if it held before.
        """
        constant = count_object(update.value)
        self.constants.add(constant)
        value = ("?old-value", COUNT)
        fluent = update.fluent
        self.result.add_effect(Forall((*variables, value), Not(Atom(fluent.function, (*fluent.args, value[0])))))
        added = Atom(fluent.function, (*fluent.args, constant))
        self.result.add_effect(Forall(variables, added) if variables else added)

    def move(self, fluent: Fluent, old: str, new: str) -> None:
        self.result.add_effect(Not(Atom(fluent.function, (*fluent.args, old))))
        self.result.add_effect(Atom(fluent.function, (*fluent.args, new)))


def classical_domain(domain: Domain, islands: list[int]) -> Domain:
    """The domain with counters as objects and the island number as flags."""
    constants: set[str] = set()
    actions = [_ActionRewriter(a, islands, constants).rewrite() for a in domain.actions]
    functions = [(n, p) for n, p in domain.functions if n != ISLAND_NUMBER.function]
    predicates = list(domain.predicates)
    predicates += [(name, [*params, ("?value", COUNT)]) for name, params in functions]
    if functions:
        predicates += [("next", [("?n", COUNT), ("?m", COUNT)]), ("less", [("?n", COUNT), ("?m", COUNT)])]
        constants.add(count_object(0))
    predicates += [(island_flag(n).predicate, []) for n in islands]
    requirements = [r for r in domain.requirements if r != ":fluents"]
    if ":conditional-effects" not in requirements and any(isinstance(e, Forall) for a in actions for e in a.effects):
        requirements.append(":conditional-effects")
    types = list(domain.types)
    if functions:
        if ":typing" not in requirements:
            requirements.insert(1, ":typing")
        types.append((COUNT, "object"))
    return replace(
        domain,
        requirements=requirements,
        types=types,
        constants=[(c, COUNT) for c in sorted(constants, key=lambda c: int(c[1:]))],
        predicates=predicates,
        functions=[],
        actions=actions,
    )


def classical_problem(problem: Problem, domain: Domain) -> Problem:
    """The problem with counter values as ``count`` objects and their order facts."""
    init: list = []
    largest = 0
    for item in problem.init:
        if not isinstance(item, tuple):
            init.append(item)
            continue
        fluent, value = item
        if fluent == ISLAND_NUMBER:
            init.append(island_flag(int(value)))
            continue
        largest = max(largest, int(value))
        init.append(Atom(fluent.function, (*fluent.args, count_object(value))))
    if not domain.constants:
        return replace(problem, init=init)
    constants = {name for name, _ in domain.constants}
    largest = max([largest, *(int(c[1:]) for c in constants)])
    values = [count_object(v) for v in range(largest + 1 + RECOVERY_HEADROOM)]
    objects = list(problem.objects) + [(v, COUNT) for v in values if v not in constants]
    init += [Atom("next", (a, b)) for a, b in zip(values, values[1:])]
    init += [Atom("less", (a, b)) for i, a in enumerate(values) for b in values[i + 1 :]]
    return replace(problem, objects=objects, init=init)
