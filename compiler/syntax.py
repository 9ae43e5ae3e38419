"""A small PDDL 2.1 syntax tree: what the compiler emits, before it is text.

Both targets (numeric and classical) build these values; :mod:`compiler.writer`
renders them. Keeping the tree separate lets the classical encoding rewrite
numeric conditions without string surgery.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Atom:
    predicate: str
    args: tuple[str, ...] = ()

    def render(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})"


@dataclass(frozen=True)
class Not:
    atom: Atom

    def render(self) -> str:
        return f"(not {self.atom.render()})"


@dataclass(frozen=True)
class Or:
    parts: tuple[Condition, ...]

    def render(self) -> str:
        return f"(or {' '.join(p.render() for p in self.parts)})"


@dataclass(frozen=True)
class Fluent:
    function: str
    args: tuple[str, ...] = ()

    def render(self) -> str:
        return f"({' '.join((self.function, *self.args))})"


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


@dataclass(frozen=True)
class Compare:
    op: str
    left: Fluent
    right: Fluent | float

    def render(self) -> str:
        right = self.right.render() if isinstance(self.right, Fluent) else _number(self.right)
        return f"({self.op} {self.left.render()} {right})"


@dataclass(frozen=True)
class NumericUpdate:
    op: str
    fluent: Fluent
    value: float

    def render(self) -> str:
        return f"({self.op} {self.fluent.render()} {_number(self.value)})"


@dataclass(frozen=True)
class Forall:
    """A universally quantified effect: ``effect`` for every binding of ``variables``."""

    variables: tuple[tuple[str, str | None], ...]
    effect: Atom | Not | NumericUpdate

    def render(self) -> str:
        listed = " ".join(f"{name} - {type_}" if type_ else name for name, type_ in self.variables)
        return f"(forall ({listed}) {self.effect.render()})"


Condition = Atom | Not | Or | Compare
Effect = Atom | Not | NumericUpdate | Forall


@dataclass
class Action:
    name: str
    parameters: list[tuple[str, str | None]]
    preconditions: list[Condition] = field(default_factory=list)
    effects: list[Effect] = field(default_factory=list)

    def add_precondition(self, condition: Condition) -> None:
        if condition not in self.preconditions:
            self.preconditions.append(condition)

    def add_effect(self, effect: Effect) -> None:
        if effect not in self.effects:
            self.effects.append(effect)

    def add_parameter(self, name: str, type_: str | None) -> None:
        if all(existing != name for existing, _ in self.parameters):
            self.parameters.append((name, type_))


@dataclass
class Domain:
    name: str
    requirements: list[str]
    types: list[tuple[str, str | None]]
    constants: list[tuple[str, str | None]]
    predicates: list[tuple[str, list[tuple[str, str | None]]]]
    functions: list[tuple[str, list[tuple[str, str | None]]]]
    actions: list[Action]


@dataclass
class Problem:
    name: str
    domain: str
    objects: list[tuple[str, str | None]]
    init: list[Atom | tuple[Fluent, float]]
    goals: list[Atom | Not]
