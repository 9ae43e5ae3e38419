"""A broken PDDL pair given to ``pelea run --domain D --problem P``: one line, in the file that is wrong.

unified-planning reads the domain and the problem as one, and its messages do not say which
file they are about; the line must name the file that holds the slip (and its line when the
parser gives one), before any node starts, exit 2, never a traceback. Also: what cannot be
executed (durative actions) is refused the same way, and the reason a planner declines a
problem reaches the user instead of an empty "no plan".
"""

from __future__ import annotations

import subprocess
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from compiler import compile_file
from compiler.output import write_outputs
from pelea_py.core.pddl_input import PddlInputError, domain_mismatch, load_task
from pelea_py.errors import describe_error
from pelea_py.planners.chain import PlannerChain
from pelea_py.planners.up_engines import solve
from tests.conftest import IPC, SCENARIO_NAMES, model_path
from tests.system import private_domain_id, session_env

CORRIDOR = Path(__file__).resolve().parent / "fixtures" / "corridor"
DOMAIN = (CORRIDOR / "domain.pddl").read_text()
PROBLEM = (CORRIDOR / "problem.pddl").read_text()
DURATIVE = """(define (domain corridor)
  (:requirements :typing :durative-actions)
  (:types room)
  (:predicates (at ?r - room) (linked ?a - room ?b - room))
  (:durative-action move
    :parameters (?from - room ?to - room)
    :duration (= ?duration 2)
    :condition (and (at start (at ?from)) (over all (linked ?from ?to)))
    :effect (and (at start (not (at ?from))) (at end (at ?to)))))
"""
LOGISTICS = IPC / "logistics00"


def _d(old: str, new: str) -> str:
    assert old in DOMAIN
    return DOMAIN.replace(old, new, 1)


def _p(old: str, new: str) -> str:
    assert old in PROBLEM
    return PROBLEM.replace(old, new, 1)


def _line_of(path: Path, text: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), start=1) if text in line)


#: name: (domain text, problem text, the file at fault, its line, what the message says)
CASES = {
    # the domain
    "domain: a parenthesis never closed": (_d("(at ?to) (not", "(at ?to (not"), PROBLEM, "domain", 8,
                                           "a parenthesis is never closed: the file ends before its ')'"),
    "domain: one parenthesis too many": (DOMAIN + ")", PROBLEM, "domain", 9, "Expected end of text"),
    "domain: an undeclared predicate": (_d("(and (at ?to)", "(and (where ?to)"), PROBLEM, "domain", 8,
                                        "'where' is no predicate or function of the domain"),
    "domain: a predicate with too few arguments": (_d("(linked ?from ?to)", "(linked ?from)"), PROBLEM, "domain", 7,
                                                   "linked has arity 2 but 1 parameters were passed"),
    "domain: an unknown type": (_d("?to - room)", "?to - place)"), PROBLEM, "domain", 6, "type: place"),
    "domain: an undeclared variable": (_d("(linked ?from ?to)", "(linked ?from ?x)"), PROBLEM, "domain", 7,
                                       "Undefined name found: x"),
    "domain: a predicate declared twice": (
        _d("(linked ?a - room ?b - room))", "(linked ?a - room ?b - room)\n (at ?x))"), PROBLEM, "domain", 5,
        "'at' is already declared (earlier in this file): unified-planning, which every node reads the task with, "
        "keeps one name space for types, predicates, functions, actions and objects, where PDDL keeps several; "
        "rename one of the two"),
    # the problem
    "problem: a parenthesis never closed": (DOMAIN, _p("(at hall)", "(at hall"), "problem", 5,
                                            "a parenthesis is never closed: the file ends before its ')'"),
    "problem: one parenthesis too many": (DOMAIN, PROBLEM + ")", "problem", 6, "Expected end of text"),
    "problem: an undeclared predicate": (DOMAIN, _p("(at hall)", "(near hall)"), "problem", 4,
                                         "'near' is no predicate or function of the domain"),
    "problem: an unknown object in the init": (DOMAIN, _p("(linked hall kitchen)", "(linked hall garden)"), "problem",
                                               4, "'garden' is not declared"),
    "problem: an unknown object in the goal": (DOMAIN, _p("(:goal (at kitchen))", "(:goal (at garden))"), "problem", 5,
                                               "'garden' is not declared"),
    "problem: a predicate with too few arguments": (DOMAIN, _p("(linked hall kitchen)", "(linked hall)"), "problem", 4,
                                                    "linked has arity 2 but 1 parameters were passed"),
    "problem: an unknown type": (DOMAIN, _p("- room)", "- place)"), "problem", 3, "undeclared type 'place'"),
    "problem: an object of the wrong type": (_d("(:types room)", "(:types room door)"),
                                             _p("hall kitchen - room", "hall - room kitchen - door"), "problem", 4,
                                             "'kitchen' is a door, but 'linked' takes a room as argument 2: The "
                                             "expression 'linked(hall, kitchen)' is not well-formed"),
    "problem: a number with no initial value": (
        _d("(linked ?a - room ?b - room))", "(linked ?a - room ?b - room))\n  (:functions (visits ?r - room))")
        .replace("(not (at ?from))", "(not (at ?from)) (increase (visits ?to) 1)"),
        _p("(linked hall kitchen))", "(linked hall kitchen) (= (visits hall) 0))"), "problem", 4,
        "(visits kitchen) has no initial value: monitoring and the simulated robot"),
    "problem: a slip, with a predicate of the domain named like a keyword": (
        _d("(at ?r - room)", "(either-side ?r - room) (at ?r - room)"), _p("(linked hall kitchen)", "(linked hall garden)"),
        "problem", 4, "'garden' is not declared"),
    "problem: written for another domain": (DOMAIN, _p("(:domain corridor)", "(:domain kitchen)").replace("- room)", "- place)"),
                                             "problem", 3, "undeclared type 'place' (is it the right domain? the problem "
                                             "is written for domain 'kitchen', and "),
    "problem: an object the domain declares as a constant": (
        _d("(:types room)", "(:types room)\n  (:constants hall - room)"), PROBLEM, "problem", 3,
        "'hall' is already declared (in the domain, or earlier in this file): unified-planning, which every node "
        "reads the task with, keeps one name space for types, predicates, functions, actions and objects, where "
        "PDDL keeps several; rename one of the two"),
    # both, or neither
    "the two files swapped": (
        PROBLEM, DOMAIN, "domain", 1,
        "this is a PDDL problem, given as the domain (--domain); are --domain and --problem swapped?"),
    "an IPC domain UP needs repaired, and a slip in the problem": (
        (LOGISTICS / "domain.pddl").read_text(),
        (LOGISTICS / "probLOGISTICS-4-0.pddl").read_text().replace("(:init", "(:init (nosuch apn1)", 1),
        "problem", 4, "'nosuch' is no predicate or function of the domain"),
    "an IPC domain UP needs repaired, with a slip of its own": (
        (LOGISTICS / "domain.pddl").read_text().replace("(at ?truck ?loc-to)", "(at ?truck)", 1),
        (LOGISTICS / "probLOGISTICS-4-0.pddl").read_text(),
        "domain", _line_of(LOGISTICS / "domain.pddl", "(at ?truck ?loc-to)"),  # the user's line, not the copy's
        "at has arity 2 but 1 parameters were passed"),
    "derived predicates": (_d("(:predicates (at ?r - room) (linked ?a - room ?b - room))",
                              "(:predicates (at ?r - room) (linked ?a - room ?b - room) (seen ?r - room))\n"
                              "  (:derived (seen ?r - room) (at ?r))"), PROBLEM, "domain", 5,
                           "derived predicates cannot be executed: pelea runs one instantaneous action at a time"),
    "either types": (_d("(at ?r - room)", "(at ?r - (either room))"), PROBLEM, "domain", 4,
                     "'either' types are not read by unified-planning"),
    "durative actions": (DURATIVE, PROBLEM, "domain", 5,
                         "durative actions cannot be executed: pelea runs one instantaneous action at a time"),
}


def _pelea_run(folder: Path, domain: str, problem: str) -> subprocess.CompletedProcess:
    folder.mkdir(parents=True)
    (folder / "domain.pddl").write_text(domain)
    (folder / "problem.pddl").write_text(problem)
    env = session_env(folder / "runs", private_domain_id())  # nodes must not start; if they did: localhost only
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "--domain", str(folder / "domain.pddl"),
                           "--problem", str(folder / "problem.pddl"), "--timeout", "60"],
                          env=env, capture_output=True, text=True, timeout=180, stdin=subprocess.DEVNULL)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """Every case's ``pelea run``, two at a time (each is one short process: nothing starts)."""
    root = tmp_path_factory.mktemp("pddl-errors")
    folders = {name: root / f"case{i}" for i, name in enumerate(CASES)}
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {name: pool.submit(_pelea_run, folders[name], domain, problem)
                   for name, (domain, problem, *_) in CASES.items()}
        return {name: (folders[name], future.result()) for name, future in futures.items()}


@pytest.mark.parametrize("name", CASES)
def test_the_one_line_names_the_file_at_fault(results, name):
    folder, done = results[name]
    _, _, at_fault, line, says = CASES[name]
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    shown = f"stdout:\n{done.stdout}\nstderr:\n{done.stderr}"
    assert done.returncode == 2, shown
    assert "Traceback" not in done.stdout + done.stderr and done.stdout == "", shown
    assert done.stderr.count("\n") == 1 and done.stderr.endswith("\n"), shown
    path = domain if at_fault == "domain" else problem
    assert done.stderr.startswith(f"{path}:{line}: "), shown
    assert says.replace("DOMAIN", str(domain)) in done.stderr, shown
    assert not [p for p in (folder / "runs").glob("*") if p.is_dir()], "a run folder was made: something started"


@pytest.mark.parametrize("name", ["domain: an undeclared predicate", "problem: an object of the wrong type",
                                  "the two files swapped", "durative actions"])
def test_pelea_check_of_a_pair_says_what_pelea_run_says(results, name):
    """Checked without starting anything, a pair's slip is the same one line as at run time."""
    folder, ran = results[name]
    checked = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", "--domain", str(folder / "domain.pddl"),
                              "--problem", str(folder / "problem.pddl")], capture_output=True, text=True, timeout=120)
    assert (checked.returncode, checked.stdout, checked.stderr) == (2, "", ran.stderr)


def test_pelea_check_of_a_pair_plans_it_once(tmp_path):
    """A pair that loads, checked: fine, or its goal out of reach named at its (:goal line."""
    def check(problem: Path) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", "--domain",
                               str(IPC / "gripper" / "domain.pddl"), "--problem", str(problem)],
                              capture_output=True, text=True, timeout=120)

    fine = check(IPC / "gripper" / "prob01.pddl")
    assert fine.returncode == 0 and fine.stdout.startswith(f"{IPC / 'gripper' / 'prob01.pddl'}: no errors"), fine.stderr
    unreachable = IPC.parent / "unreachable-gripper.pddl"
    line = next(n for n, row in enumerate(unreachable.read_text().splitlines(), 1) if "(:goal" in row.lower())
    out_of_reach = check(unreachable)
    assert out_of_reach.returncode == 2
    assert out_of_reach.stderr.startswith(f"{unreachable}:{line}: no plan can reach the goal: "), out_of_reach.stderr
    given_as_model = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", str(unreachable)],
                                    capture_output=True, text=True, timeout=60)
    assert "a PDDL file, not a use-case model: check a pair with pelea check --domain" in given_as_model.stderr


def test_a_missing_problem_file_is_named(tmp_path):
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "--domain", str(tmp_path / "domain.pddl"),
                           "--problem", str(tmp_path / "nowhere.pddl"), "--runs-dir", str(tmp_path / "runs")],
                          env=session_env(tmp_path / "runs", private_domain_id()), capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert done.stderr.startswith(f"{tmp_path / 'nowhere.pddl'}"), done.stderr


# ---------------------------------------------------------------------------------------------
# What is not an error: the compiler's own output, published benchmarks, common leniencies
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_every_shipped_scenario_loads_for_both_targets(tmp_path, target):
    """The execution check accepts everything the compiler writes."""
    for name in SCENARIO_NAMES:
        out = tmp_path / name
        write_outputs(out, compile_file(model_path(name), target=target).files)
        for problem in sorted(out.glob("problem*.pddl")):
            load_task(out / "domain.pddl", problem)


@pytest.mark.parametrize("folder", ["blocks", "gripper", "logistics00"])
def test_ipc_pairs_load(folder):
    problem = sorted((IPC / folder).glob("prob*.pddl"))[0]
    load_task(IPC / folder / "domain.pddl", problem)


@pytest.mark.parametrize(("requirements", "precondition"), [
    (":strips", "(and (at ?from) (not (at ?to)))"),  # typing and a negation, neither declared: as planners allow
    (":adl", "(and (at ?from) (not (at ?to)) (or (linked ?from ?to) (linked ?to ?from)))"),
])
def test_sloppy_but_common_requirements_are_accepted(tmp_path, requirements, precondition):
    """Planners (and unified-planning) take what a domain uses without declaring it: so does pelea."""
    domain = tmp_path / "domain.pddl"
    domain.write_text(_d(":strips :typing", requirements).replace("(and (at ?from) (linked ?from ?to))", precondition))
    (tmp_path / "problem.pddl").write_text(_p("(:domain corridor)", "(:domain another-name)"))
    load_task(domain, tmp_path / "problem.pddl")


def test_a_problem_naming_another_domain_is_said_and_still_planned(tmp_path):
    """Planners take a problem whose (:domain …) names another domain: pelea too, with a warning."""
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "problem.pddl").write_text(_p("(:domain corridor)", "(:domain Kitchen)"))
    assert domain_mismatch(tmp_path / "domain.pddl", tmp_path / "problem.pddl") == (
        f"{tmp_path / 'problem.pddl'}:2",
        f"the problem is written for domain 'Kitchen', and {tmp_path / 'domain.pddl'} defines domain 'corridor'")
    load_task(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "--domain", str(tmp_path / "domain.pddl"),
                           "--problem", str(tmp_path / "problem.pddl"), "--runs-dir", str(tmp_path / "runs"),
                           "--timeout", "120"], env=session_env(tmp_path / "runs", private_domain_id()),
                          capture_output=True, text=True, timeout=180, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stderr.startswith(f"{tmp_path / 'problem.pddl'}:2: warning: the problem is written for domain 'Kitchen'")
    (tmp_path / "problem.pddl").write_text(_p("(:domain corridor)", "(:domain CORRIDOR)"))
    assert domain_mismatch(tmp_path / "domain.pddl", tmp_path / "problem.pddl") is None  # PDDL names ignore case
    (tmp_path / "problem.pddl").write_text("; once for (:domain old-name)\n" + PROBLEM)
    assert domain_mismatch(tmp_path / "domain.pddl", tmp_path / "problem.pddl") is None  # a comment is no name


def test_a_pair_read_in_process_says_the_same(tmp_path):
    """Every node loads the pair through the same function: the same one line."""
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "problem.pddl").write_text(_p("(at hall)", "(near hall)"))
    with pytest.raises(PddlInputError) as raised:
        load_task(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    assert str(raised.value).startswith(f"{tmp_path / 'problem.pddl'}:4: ")


# ---------------------------------------------------------------------------------------------
# A planner that declines a problem says why
# ---------------------------------------------------------------------------------------------

@pytest.fixture()
def durative(tmp_path):
    """The durative pair as unified-planning reads it, past pelea's own refusal."""
    from pelea_py.core.task import Task

    (tmp_path / "domain.pddl").write_text(DURATIVE)
    (tmp_path / "problem.pddl").write_text(PROBLEM)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # UP's simulator "cannot establish" it can: that is the point
        task = Task.from_files(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    return tmp_path, task


@pytest.mark.parametrize("engine", ["fast-downward", "enhsp-opt"])
def test_a_planner_that_cannot_take_the_problem_says_what_it_lacks(durative, engine):
    _, task = durative
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "cannot establish" warning: it is asked first
        outcome = solve(task.problem, engine=engine)
    assert outcome.steps is None and outcome.status == "does not support durative actions"


def test_no_plan_gives_every_engines_reason(durative):
    folder, task = durative
    replanner = PlannerChain(folder / "domain.pddl", folder / "problem.pddl", engine="enhsp-opt")
    replanner._task = task  # what load_task would refuse: the planners' own answer is under test
    outcome = replanner.plan(task.initial_state())
    assert outcome.steps is None
    assert outcome.status == ("enhsp-opt: does not support durative actions; "
                              "fast-downward: does not support durative actions")


def test_an_exception_without_a_message_is_named_by_its_kind():
    assert describe_error(NotImplementedError()) == "NotImplementedError"
    assert describe_error(RuntimeError("planner\n  crashed")) == "planner crashed"

