"""Loading any PDDL domain/problem pair, including real-world files with quirks.

unified-planning's reader is strict where published benchmarks are not: IPC
logistics00 declares ``(in ?obj ?obj)``, a repeated parameter name that UP
reads as arity 1 while every planner reads arity 2. Declaration parameter
names carry no meaning, so when UP refuses a file we let AI-Planning's
``pddl`` parser read it, give repeated declaration parameters distinct names,
and hand the re-printed text to UP. Anything else wrong is reported with the
file and, where the parser knows it, the line.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import pddl
from pddl.core import Domain
from pddl.formatter import domain_to_string
from pddl.logic import Predicate, Variable
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # unified-planning is imported when a task is loaded: ~1.6 s nobody else should pay
    from unified_planning.environment import Environment
    from unified_planning.model import Problem

    from pelea_py.world import Task


class PddlInputError(Exception):
    """A domain or problem file that cannot be loaded, with where and why."""


def load_task(domain: str | Path, problem: str | Path, environment: Environment | None = None) -> Task:
    """Read a domain/problem pair into a :class:`Task`, repairing known benign quirks.

    ``environment``: a separate UP environment, for a task used from another thread.
    """
    from pelea_py.world import Task

    for path in (domain, problem):
        if not Path(path).is_file():
            raise PddlInputError(f"{path}:1: no such file")
    try:
        return Task(_read(domain, problem, environment))
    except Exception as first:  # UP raises SyntaxError, UPException and others
        repaired = distinct_declaration_parameters(domain)
        if repaired is None:
            raise PddlInputError(_describe(domain, problem, first)) from None
        with tempfile.TemporaryDirectory(prefix="pelea-domain-") as folder:
            fixed = Path(folder) / "domain.pddl"
            fixed.write_text(repaired, encoding="utf-8")
            try:
                return Task(_read(fixed, problem, environment))
            except Exception as second:
                raise PddlInputError(_describe(domain, problem, second)) from None


def _read(domain: str | Path, problem: str | Path, environment: Environment | None) -> Problem:
    from unified_planning.io import PDDLReader

    return PDDLReader(environment=environment).parse_problem(str(domain), str(problem))


def distinct_declaration_parameters(domain: str | Path) -> str | None:
    """The domain re-printed with unique predicate parameter names, or None if that is not the issue."""
    try:
        parsed: Domain = pddl.parse_domain(str(domain))
    except Exception:
        return None
    changed = False
    predicates = []
    for predicate in parsed.predicates:
        names = [t.name for t in predicate.terms]
        if len(set(names)) == len(names):
            predicates.append(predicate)
            continue
        changed = True
        terms = [Variable(f"{name}{i}", getattr(term, "type_tags", None)) for i, (name, term) in enumerate(zip(names, predicate.terms))]
        predicates.append(Predicate(predicate.name, *terms))
    if not changed:
        return None
    rebuilt = Domain(
        parsed.name,
        requirements=parsed.requirements,
        types=parsed.types,
        constants=parsed.constants,
        predicates=predicates,
        functions=getattr(parsed, "functions", None),
        actions=parsed.actions,
    )
    return domain_to_string(rebuilt)


_LINE = re.compile(r"line:? (\d+)")


def _describe(domain: str | Path, problem: str | Path, error: Exception) -> str:
    text = " ".join(str(error).split())
    match = _LINE.search(text)
    line = match.group(1) if match else "1"
    which = problem if "problem" in text.lower() and "domain" not in text.lower() else domain
    return f"{which}:{line}: cannot load this PDDL: {text}"
