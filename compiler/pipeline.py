"""Model file in, the texts of every output file out: read, check, formalize, render."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from compiler import catalogue_skeleton, checks
from compiler.classical import check_classical, classical_domain, classical_problem
from compiler.errors import ModelError, ModelWarning
from compiler.formalize import RESUME_NOMINAL_FLOW, Formalizer, restorer_name
from compiler.model import FactKind, UseCase
from compiler.problems import numeric_problem
from compiler.reader import read_model
from compiler.recovery import after_an_event, check_recovery
from compiler.syntax import Domain, Not
from compiler.writer import render_domain, render_problem
from compiler.yaml_text import dump

TARGETS = ("numeric", "classical")


@dataclass(frozen=True)
class CompiledUseCase:
    """The generated texts, keyed by file name, and the model they came from."""

    model: UseCase
    target: str
    files: dict[str, str]
    warnings: tuple[ModelWarning, ...] = ()
    #: Each compiled problem's name -> its file (``problem.pddl`` when it is the only one written).
    problem_file_of: dict[str, str] = field(default_factory=dict)

    @property
    def domain(self) -> str:
        return self.files["domain.pddl"]

    def problem_files(self) -> list[str]:
        return sorted(n for n in self.files if n.startswith("problem"))


def compile_file(path: str | Path, target: str = "numeric", problem: str | None = None) -> CompiledUseCase:
    """Compile one model; raise :class:`ModelError` before producing anything if it is wrong."""
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {', '.join(TARGETS)}")
    model = read_model(path)
    warnings = checks.check(model)
    if target == "classical":
        check_classical(model)
    problems = list(model.problems)
    if problem is not None:
        problems = [p for p in problems if p.name == problem]
        if not problems:
            names = ", ".join(p.name for p in model.problems) or "none"
            raise ModelError(model.where, f"no problem named '{problem}' in the model (problems: {names})")
    domain = numeric_domain = Formalizer(model).domain()
    check_recovery(model, numeric_domain)
    pddl_problems = [numeric_problem(model, p) for p in problems]
    if any(isinstance(g, Not) for p in pddl_problems for g in p.goals):
        if ":negative-preconditions" not in domain.requirements:
            domain.requirements.append(":negative-preconditions")
    if target == "classical":
        domain = classical_domain(domain, [0, *(i.number for i in model.islands)] if model.has_recovery else [])
        pddl_problems = [classical_problem(p, domain) for p in pddl_problems]
    files = {"domain.pddl": render_domain(domain)}
    problem_file_of = {}
    for source, pddl_problem in zip(problems, pddl_problems):
        name = problem_file_of[source.name] = "problem.pddl" if len(pddl_problems) == 1 else f"problem-{pddl_problem.name}.pddl"
        files[name] = render_problem(pddl_problem)
    sensed = {s.name: s.arity for s in model.predicates.values() if s.kind is FactKind.SENSED}
    robot_actions = _robot_actions(numeric_domain, bookkeeping_actions(model))
    files["high_to_low.yaml"] = catalogue_skeleton.high_to_low(domain.name, robot_actions)
    files["low_to_high.yaml"] = catalogue_skeleton.low_to_high(model.name, sensed)
    files["usecase.yaml"] = _manifest(model, target, domain, robot_actions)
    return CompiledUseCase(model, target, files, tuple(warnings), problem_file_of)


def bookkeeping_actions(model: UseCase) -> list[str]:
    """The architecture's own actions: restorers and the resume before any island, never the robot's."""
    names = [restorer_name(i) for i in model.islands]
    return [*names, RESUME_NOMINAL_FLOW] if model.events else names


def _robot_actions(numeric_domain: Domain, bookkeeping: list[str]) -> dict[str, list[str]]:
    """Each action the robot performs, with its parameter names as the expert's model gives them.

    Taken from the numeric domain: the classical target only appends counter-value
    parameters, which are the compiler's, not the robot's.
    """
    return {
        a.name: [p.lstrip("?") for p, _ in a.parameters] for a in numeric_domain.actions if a.name not in bookkeeping
    }


def _manifest(model: UseCase, target: str, domain: Domain, robot_actions: dict[str, list[str]]) -> str:
    """What the architecture needs to know beyond PDDL: sensed facts, islands, events, robot actions."""
    body = {
        "format": 1,
        "name": model.name,
        "target": target,
        "sensed": sorted(s.name for s in model.predicates.values() if s.kind is FactKind.SENSED),
        "static": sorted(s.name for s in model.predicates.values() if s.kind is FactKind.STATIC),
        "predicates": {s.name: s.arity for s in model.predicates.values()},
        "actions": {
            a.name: {
                "parameters": [p.lstrip("?") for p, _ in a.parameters],
                "robot_parameters": robot_actions[a.name],
            }
            for a in domain.actions
            if a.name in robot_actions
        },
        "bookkeeping": bookkeeping_actions(model),
        "islands": [
            {
                "number": i.number,
                "name": i.name,
                "restoration_point": i.restoration_point,
                "restoration_point_actions": [a.name for a in model.actions_from(i.restoration_point)],
                "restorer": restorer_name(i),
                "after_an_event": after_an_event(model, i),  # restarts, or resumes the facts it keeps
            }
            for i in model.islands
        ],
        "events": {
            e.name: {
                "params": [{"name": p.name, "type": p.type} for p in e.params],
                "add": [[f.predicate, *f.args] for f in e.adds],
                "delete": [[f.predicate, *f.args] for f in e.deletes],
                "corrective_actions": [c.name for c in e.corrective_actions],
            }
            for e in model.events
        },
    }
    return "# What the architecture needs beyond the PDDL files (generated; do not edit).\n" + dump(body)
