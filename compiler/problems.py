"""Problem generation: the expert's objects, initial state and goals.

With islands or events, the initial state also says the nominal flow can
continue and that no island has been entered yet; loop counters the expert
left unset start at 0.
"""

from __future__ import annotations

from compiler.formalize import CAN_CONTINUE, ISLAND_NUMBER, literal
from compiler.model import Problem, UseCase
from compiler.syntax import Atom, Fluent
from compiler.syntax import Problem as PddlProblem


def loop_counters(model: UseCase) -> set[str]:
    """The functions for-loops count with: every value of theirs the expert leaves unset starts at 0."""
    return {loop.counter for loop in model.for_loops}


def numeric_problem(model: UseCase, problem: Problem) -> PddlProblem:
    init: list[Atom | tuple[Fluent, float]] = [Atom(f.predicate, f.args) for f in problem.init_facts]
    values = {(v.function, v.args): v.value for v in problem.init_values}
    if model.has_recovery:
        init.append(CAN_CONTINUE)
        values.setdefault((ISLAND_NUMBER.function, ()), 0)
    for counter in loop_counters(model):
        for args in model.ground_args(model.functions[counter], problem):
            values.setdefault((counter, args), 0)
    init += [(Fluent(name, args), value) for (name, args), value in values.items()]
    return PddlProblem(
        name=problem.name,
        domain=model.name,
        objects=[(o.name, o.type if model.typed else None) for o in problem.objects],
        init=init,
        goals=[literal(g) for g in problem.goals],
    )
