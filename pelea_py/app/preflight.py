"""Every check a run makes before any node starts, without writing or starting anything.

``pelea check``, ``pelea compile`` and ``pelea run`` share it: the model's own
checks (errors and warnings), the problem to run, and the catalogues — found
next to the model, in ``--catalogue DIR`` or shipped with a scenario — read
against the compiled use case, for the target that will run. A slip is found
here, in the expert's words and at its line, and never as a replanning loop on
the robot.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from compiler import CompiledUseCase, ModelError, compile_file
from compiler.errors import ModelWarning
from compiler.model import UseCase
from compiler.reader import read_model
from pelea_py.core.catalogue import CatalogueError, check_catalogues
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.errors import PeleaError

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
CATALOGUES = ROOT / "catalogues"
HIGH, LOW = "high_to_low.yaml", "low_to_high.yaml"


class PreflightError(PeleaError):
    """A run that must not start: the message names the file, line and what to do."""


@dataclass(frozen=True)
class Catalogues:
    """The two catalogue files a run uses (None: identity) and where they were found."""

    high_to_low: Path | None = None
    low_to_high: Path | None = None
    origin: str = "identity"

    def describe(self) -> str:
        if self.high_to_low is None and self.low_to_high is None:
            return "catalogues: identity (every action sent as it is, every sensed predicate read as it is)"
        parts = [f"{label} {path}" for label, path in (("highToLow", self.high_to_low), ("lowToHigh", self.low_to_high))
                 if path is not None]
        return f"catalogues ({self.origin}): {', '.join(parts)}"


@dataclass
class CheckedModel:
    """A model compiled in memory for one target, with the catalogues that go with it."""

    compiled: CompiledUseCase
    info: UseCaseInfo
    catalogues: Catalogues
    warnings: list[str] = field(default_factory=list)
    problem: str | None = None  # the problem asked for (None: the model's only one)


def model_path(scenario: str) -> Path:
    """A shipped scenario's name, or a path to a model file."""
    given = Path(scenario)
    if given.suffix == ".xml" or given.exists():
        return given
    shipped = SCENARIOS / scenario / "model.xml"
    if shipped.is_file():
        return shipped
    known = ", ".join(sorted(p.name for p in SCENARIOS.iterdir() if (p / "model.xml").is_file()))
    raise PreflightError(f"unknown scenario '{scenario}' (scenarios: {known}; or give a model .xml)")


def find_catalogues(model: Path, use_case: str, directory: Path | None, overrides: dict[str, Path]) -> Catalogues:
    """``--set NODE.catalogue=F`` first, then ``--catalogue DIR``, the model's folder, a scenario's shipped pair."""
    if directory is not None:
        if not directory.is_dir():
            raise PreflightError(f"--catalogue {directory}: no such folder")
        found = Catalogues(_file(directory / HIGH), _file(directory / LOW), f"from {directory}")
        if found.high_to_low is None and found.low_to_high is None:
            raise PreflightError(f"--catalogue {directory}: the folder has neither {HIGH} nor {LOW}")
    else:
        found = Catalogues(_file(model.parent / HIGH), _file(model.parent / LOW), "from the model's folder")
        shipped_scenario = model.resolve().parent.parent == SCENARIOS.resolve()
        if found.high_to_low is None and found.low_to_high is None and shipped_scenario:
            shipped = CATALOGUES / use_case
            found = Catalogues(_file(shipped / HIGH), _file(shipped / LOW), "shipped with the scenario")
    if overrides:
        found = Catalogues(overrides.get("high_to_low", found.high_to_low),
                           overrides.get("low_to_high", found.low_to_high), "as --set")
    if found.high_to_low is None and found.low_to_high is None:
        return Catalogues()
    return found


def _file(path: Path) -> Path | None:
    return path if path.is_file() else None


def check_model(model: Path, target: str, problem: str | None, catalogues: Catalogues,
                one_problem: bool = False) -> CheckedModel:
    """Compile in memory and read the catalogues against it; ModelError or PreflightError on a slip."""
    compiled = compile_file(model, target=target, problem=problem)
    if one_problem:
        _check_one_problem(compiled)
    info = UseCaseInfo.parse(compiled.files["usecase.yaml"])
    warnings = [str(w) for w in compiled.warnings]
    try:
        warnings += check_catalogues(info, catalogues.high_to_low, catalogues.low_to_high)
    except CatalogueError as error:
        raise PreflightError(f"{error} ({target} target)" if target != "numeric" else str(error)) from None
    return CheckedModel(compiled, info, catalogues, warnings, problem)


def check_robot_catalogue(path: Path, info: UseCaseInfo | None, high_to_low: Path | None) -> None:
    """A robot catalogue (``--robot FILE``) read, checked against the ROS 2 types it names, and found to
    bind every command highToLow can send: PreflightError at its line otherwise."""
    from pelea_py.core.catalogue import HighToLow
    from pelea_py.core.robot_catalogue import RobotCatalogueError
    from pelea_py.ros.interface_types import load_checked  # the types are imported: a ROS environment

    try:
        catalogue = load_checked(str(path))
        catalogue.check_commands(HighToLow(high_to_low, info).commands_sent())
    except (RobotCatalogueError, CatalogueError) as error:
        raise PreflightError(str(error)) from None


#: How long ``pelea check`` lets the planner try to prove a problem's goal unreachable (nothing is
#: said when it runs out: only a proof is an error).
GOAL_PROOF_SECONDS = 5.0


def check_goals_reachable(compiled: CompiledUseCase, limit: float = GOAL_PROOF_SECONDS,
                          recoveries: bool = False) -> list[str]:
    """Each compiled problem planned once: a goal no plan can reach is an error at the problem, before
    any robot moves (it compiled, but the session would end in "no plan" after the nodes started).
    Returns the warnings of the plans found: where one leaves the drawn flow, and with ``recoveries``
    where a recovery does, after any event at any step (:mod:`pelea_py.app.recoveries`)."""
    from compiler.drawn_flow import leaves_drawn_flow
    from pelea_py.planners.kairos import first_plan

    warnings = []
    for problem in compiled.model.problems:
        name = compiled.problem_file_of.get(problem.name)
        if name is None:
            continue  # --problem chose another
        steps, why = first_plan(compiled.domain, compiled.files[name], limit)
        if why is not None:
            raise ModelError(problem.where, f"problem '{problem.name}' can never reach its goal: {why}")
        departure = leaves_drawn_flow(compiled.model, [(s.name, s.args) for s in steps or ()], problem.name)
        if departure is not None and steps:  # again, passing over arrows that change nothing
            departure = _leaves_with_facts(compiled, compiled.files[name], problem.name, steps)
        if departure is None and recoveries and steps:
            from pelea_py.app.recoveries import recovery_leaving_flow

            info = UseCaseInfo.parse(compiled.files["usecase.yaml"])
            departure = recovery_leaving_flow(compiled.model, compiled.domain, compiled.files[name], problem, steps,
                                              info)
        if departure is not None:
            warnings.append(str(departure))
    return warnings


def _leaves_with_facts(compiled: CompiledUseCase, problem_text: str, problem: str, steps) -> ModelWarning | None:
    from compiler.drawn_flow import leaves_drawn_flow
    from pelea_py.app.recoveries import states_along
    from pelea_py.core.task import Task

    task = Task.from_texts(compiled.domain, problem_text)
    before = [task.initial_state(), *states_along(task, steps, task.initial_state())][: len(steps)]
    return leaves_drawn_flow(compiled.model, [(s.name, s.args) for s in steps], problem, facts_before=[s.facts for s in before])


def check_scenario(scenario: str, target: str = "numeric", problem: str | None = None,
                   catalogue_dir: Path | None = None, overrides: dict[str, Path] | None = None) -> CheckedModel:
    """What ``pelea run SCENARIO`` checks: the model, one problem to run, its catalogues."""
    model = model_path(scenario)
    catalogues = find_catalogues(model, read_model(model).name, catalogue_dir, overrides or {})
    return check_model(model, target, problem, catalogues, one_problem=True)


def object_types(model: UseCase, problem: str | None) -> dict[str, list[str]]:
    """Each object of the (chosen or only) problem with its type and the types above it."""
    chosen = [p for p in model.problems if problem is None or p.name == problem][:1]
    types: dict[str, list[str]] = {}
    for obj in (o for p in chosen for o in p.objects):
        chain, kind = [], obj.type
        while kind and kind != "object" and kind not in chain:
            chain.append(kind)
            kind = model.type_parents.get(kind)
        types[obj.name] = chain
    return types


def _check_one_problem(compiled: CompiledUseCase) -> None:
    model = compiled.model
    if not model.problems:
        raise ModelError(model.where, "the model defines no problem to run; add a <problem> (objects, init, goal)")
    if len(compiled.problem_files()) > 1:
        names = ", ".join(p.name for p in model.problems)
        raise ModelError(model.where, f"the model has {len(model.problems)} problems ({names}); choose one with "
                                      "--problem NAME")
