"""The names a model may use: one PDDL name space, no keywords, none of the compiler's own.

Types, predicates, functions, actions and objects all become PDDL names, and a
planner's reader (unified-planning's among them) takes them as one name space:
an action named like a predicate is rejected only when the PDDL is loaded, long
after the expert could have been told. Events, states, islands and problems
never reach the PDDL as names, so they only have to be unique among their kind.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from compiler import vocabulary
from compiler.errors import ModelError, SourceRef
from compiler.model import UseCase

#: Names the formalization declares itself (paper, section 5; the classical target).
RESERVED = frozenset(
    {vocabulary.CAN_CONTINUE, vocabulary.RESTORE, vocabulary.RESTORE_ACTION, vocabulary.ISLAND_NUMBER,
     "count", "next", "less", "object"}
)

#: PDDL words a reader takes as syntax wherever they appear.
PDDL_KEYWORDS = frozenset(
    {
        "and", "or", "not", "imply", "forall", "exists", "when", "either", "define", "domain", "problem",
        "increase", "decrease", "assign", "scale-up", "scale-down", "minimize", "maximize", "total-time",
        "preference", "number",
    }
)

#: Names the compiler generates per island and per counter value.
_GENERATED = (
    (re.compile(re.escape(vocabulary.RESTORER_PREFIX) + r"\d+"), "the restorer action of an island"),
    (re.compile(r"in-island-\d+"), "the classical target's island flag"),
    (re.compile(re.escape(vocabulary.RESUME_NOMINAL_FLOW)), "the recovery before any island"),
)
#: Counter values of the classical target: objects ``n0 … nK`` (only with functions).
_COUNT_OBJECT = re.compile(r"n\d+")


def _pddl_names(model: UseCase) -> Iterator[tuple[str, str, SourceRef]]:
    """Every name that becomes a PDDL name: (kind, name, where)."""
    for decl in model.types:
        yield "type", decl.name, decl.where
    for signature in model.predicates.values():
        yield "predicate", signature.name, signature.where
    for signature in model.functions.values():
        yield "function", signature.name, signature.where
    for action in model.actions:
        yield "action", action.name, action.where
    for event in model.events:
        for corrective in event.corrective_actions:
            yield "corrective action", corrective.name, corrective.where


def _reserved_reason(name: str, model: UseCase) -> str | None:
    if name in PDDL_KEYWORDS:
        return "a PDDL keyword"
    if name in RESERVED:
        return "reserved by the compiler"
    for pattern, meaning in _GENERATED:
        if pattern.fullmatch(name):
            return f"the name the compiler gives {meaning}"
    if model.functions and _COUNT_OBJECT.fullmatch(name):
        return "the name the classical target gives a counter value"
    return None


def check_names(model: UseCase) -> None:
    """Keywords, generated names and clashes across kinds, at the element that is wrong."""
    seen: dict[str, tuple[str, int]] = {}
    for kind, name, where in _pddl_names(model):
        reason = _reserved_reason(name, model)
        if reason is not None:
            raise ModelError(where, f"'{name}' is {reason}; rename the {kind}")
        if name in seen and seen[name][0] != kind:
            other, line = seen[name]
            raise ModelError(
                where,
                f"the {kind} '{name}' has the name of the {other} at line {line}; "
                "types, predicates, functions, actions and objects share one name space: rename one",
            )
        seen.setdefault(name, (kind, where.line))
    _check_unique(((i.name, i.where) for i in model.islands), "island")  # the editor and timelines tell them by name
    _check_unique(((e.name, e.where) for e in model.events), "event")
    _check_unique(((p.name, p.where) for p in model.problems), "problem")
    for problem in model.problems:
        for obj in problem.objects:
            reason = _reserved_reason(obj.name, model)
            if reason is not None:
                raise ModelError(obj.where, f"'{obj.name}' is {reason}; rename the object")
            if obj.name in seen:
                other, line = seen[obj.name]
                raise ModelError(
                    obj.where,
                    f"the object '{obj.name}' has the name of the {other} at line {line}; "
                    "objects share one name space with types, predicates, functions and actions: rename one",
                )


def _check_unique(named, kind: str) -> None:
    first: dict[str, int] = {}
    for name, where in named:
        if name in first:
            raise ModelError(where, f"{kind} '{name}' is defined twice (first at line {first[name]}); rename one")
        first[name] = where.line
