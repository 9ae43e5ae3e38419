"""Rendering the syntax tree as PDDL text, laid out like the paper's figures."""

from __future__ import annotations

from compiler.syntax import Action, Domain, Fluent, Problem, _number


def _typed_list(items: list[tuple[str, str | None]]) -> str:
    """``?a ?b - t ?c - u`` for typed lists; plain names for untyped ones."""
    return " ".join(f"{name} - {type_}" if type_ else name for name, type_ in items)


def _conjunction(parts: list[str], indent: str) -> str:
    if not parts:
        return "(and)"
    if len(parts) == 1:
        return parts[0]
    return "(and " + f"\n{indent}".join(parts) + ")"


def render_action(action: Action) -> str:
    lines = [f"  (:action {action.name}", f"   :parameters ({_typed_list(action.parameters)})"]
    lines.append(f"   :precondition {_conjunction([c.render() for c in action.preconditions], ' ' * 22)}")
    lines.append(f"   :effect {_conjunction([e.render() for e in action.effects], ' ' * 16)})")
    return "\n".join(lines)


def _types_block(types: list[tuple[str, str | None]]) -> str:
    by_parent: dict[str, list[str]] = {}
    for name, parent in types:
        by_parent.setdefault(parent or "object", []).append(name)
    lines = [f"{' '.join(names)} - {parent}" for parent, names in by_parent.items()]
    return "  (:types " + "\n          ".join(lines) + ")\n"


def _signature(name: str, params: list[tuple[str, str | None]]) -> str:
    listed = _typed_list(params)
    return f"({name} {listed})" if listed else f"({name})"


def render_domain(domain: Domain) -> str:
    parts = [f"(define (domain {domain.name})\n", f"  (:requirements {' '.join(domain.requirements)})\n"]
    if domain.types:
        parts.append(_types_block(domain.types))
    if domain.constants:
        parts.append(f"  (:constants {_typed_list(domain.constants)})\n")
    predicates = "\n               ".join(_signature(n, p) for n, p in domain.predicates)
    parts.append(f"  (:predicates {predicates})\n")
    if domain.functions:
        functions = "\n              ".join(_signature(n, p) for n, p in domain.functions)
        parts.append(f"  (:functions {functions})\n")
    for action in domain.actions:
        parts.append("\n" + render_action(action) + "\n")
    parts.append(")\n")
    return "".join(parts)


def _init_item(item) -> str:
    if isinstance(item, tuple):
        fluent, value = item
        assert isinstance(fluent, Fluent)
        return f"(= {fluent.render()} {_number(value)})"
    return item.render()


def render_problem(problem: Problem) -> str:
    objects = _typed_list(problem.objects)
    init = "\n         ".join(_init_item(i) for i in problem.init)
    goals = _conjunction([g.render() for g in problem.goals], "               ")
    return (
        f"(define (problem {problem.name})\n"
        f"  (:domain {problem.domain})\n"
        f"  (:objects {objects})\n"
        f"  (:init {init})\n"
        f"  (:goal {goals}))\n"
    )
