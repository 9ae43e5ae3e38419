"""Loading any PDDL domain/problem pair, including real-world files with quirks.

unified-planning's reader is strict where published benchmarks are not: IPC
logistics00 declares ``(in ?obj ?obj)``, a repeated parameter name that UP
reads as arity 1 while every planner reads arity 2. Declaration parameter
names carry no meaning, so when UP refuses a file we let AI-Planning's
``pddl`` parser read it, give repeated declaration parameters distinct names,
and hand the re-printed text to UP. Anything else wrong is reported with the
file and, where the parser knows it, the line: the file that holds the slip, which
UP's own messages never say (it reads the pair as one), so the domain is read
alone to tell. A task the sequential simulator cannot execute (durative
actions, processes, derived predicates) is refused the same way. Like the
planners, pelea takes what a domain uses without declaring it in its
``(:requirements …)``.
"""

from __future__ import annotations

import functools
import re
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import pddl
from pddl.core import Domain
from pddl.formatter import domain_to_string
from pddl.logic import Predicate, Variable

from pelea_py.core.task_kind import describe_features
from pelea_py.errors import PeleaError

if TYPE_CHECKING:  # unified-planning is imported when a task is loaded: a cost nobody else should pay
    from unified_planning.environment import Environment
    from unified_planning.model import Problem

    from pelea_py.core.task import Task


class PddlInputError(PeleaError):
    """A domain or problem file that cannot be loaded, with where and why."""


def load_task(domain: str | Path, problem: str | Path, environment: Environment | None = None) -> Task:
    """Read a domain/problem pair into a :class:`Task`, repairing known benign quirks.

    ``environment``: a separate UP environment, for a task used from another thread.
    PddlInputError (``FILE:LINE: why``, the file being the one that holds the slip) when
    the pair cannot be read, declares less than it uses, or cannot be executed.
    """
    from pelea_py.core.task import Task

    for path in (domain, problem):
        if not Path(path).is_file():
            raise PddlInputError(f"{path}:1: no such file")
    read = _load(domain, problem, environment)
    _check_executable(read, domain, problem)
    return Task(read)


def _load(domain: str | Path, problem: str | Path, environment: Environment | None) -> Problem:
    try:
        return _read(domain, problem, environment)
    except Exception as first:  # UP raises SyntaxError, UPException, KeyError and others
        repaired = distinct_declaration_parameters(domain)
        if repaired is None:
            raise PddlInputError(_describe(domain, problem, first, domain)) from None
        with tempfile.TemporaryDirectory(prefix="pelea-domain-") as folder:
            fixed = Path(folder) / "domain.pddl"
            fixed.write_text(repaired, encoding="utf-8")
            try:
                return _read(fixed, problem, environment)
            except Exception as second:
                raise PddlInputError(_describe(domain, problem, second, fixed)) from None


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
        terms = [Variable(f"{name}{i}", getattr(term, "type_tags", None))
                 for i, (name, term) in enumerate(zip(names, predicate.terms))]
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


_LINE = re.compile(r"\bline:?\s*(\d+)", re.IGNORECASE)
_POSITION = re.compile(r"[,.]?\s*\(?(error )?(from |found )?(at )?(line:?\s*\d+,\s*col:?\s*\d+( to )?)+\)?\.?",
                       re.IGNORECASE)
_WRAPPED = re.compile(r"\b\w+(Error|Exception)\((['\"])(.*?)\2\)")
_DEFINES = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)


def _describe(domain: str | Path, problem: str | Path, error: Exception, domain_read: str | Path) -> str:
    """``FILE:LINE: cannot load this PDDL: why`` for the file that holds the slip.

    UP reads the pair as one, so its message does not say which file it is about:
    the domain read alone tells. ``domain_read`` is the domain as UP got it (a
    repaired copy has other lines than the user's file).
    """
    swapped = _swapped(domain, problem)
    if swapped:
        return swapped
    unread = _unread_construct(domain, problem)
    if unread:
        return unread
    alone = _domain_error(domain_read)
    culprit, fault = (domain, alone) if alone is not None else (problem, error)
    text = _text(fault)
    if alone is not None and Path(domain_read) != Path(domain):  # positions in our re-printed copy, not the user's file
        line = _line_in_original(domain, domain_read, text)
        return f"{domain}:{line}: cannot load this PDDL: {_POSITION.sub('', text).strip()}"
    match = _LINE.search(text)
    line = match.group(1) if match else _line_of_name(culprit, fault, culprit == domain)
    if isinstance(fault, KeyError) and _is_type_at(culprit, line, text):
        text = text.replace("undeclared name", "undeclared type", 1)
    if culprit == domain:
        text = text.replace("(in the domain, or earlier in this file)", "(earlier in this file)")
    if "found end of text" in text:  # the parser is at the end: the file's last line, where a ')' is missing
        line, text = str(_last_line(culprit) or line), "a parenthesis is never closed: the file ends before its ')'"
    mismatch = domain_mismatch(domain, problem) if culprit == problem else None
    other = f" (is it the right domain? {mismatch[1]})" if mismatch else ""
    shown = _POSITION.sub("", _CHAR.sub(r" (column \1)", text)).strip()  # the line is said in front: only the column
    explained = _explain(text, domain) or (_wrong_argument(text, domain, problem) if culprit == problem else "")
    return f"{culprit}:{line}: cannot load this PDDL: {explained}{shown}{other}"


_CHAR = re.compile(r"\s*\(at char \d+\),?\s*\(line:?\s*\d+,\s*col:?\s*(\d+)\)")


def _last_line(path: str | Path) -> int | None:
    """The number of the file's last line with something on it (None: unreadable)."""
    try:
        lines = Path(path).read_text(encoding="utf-8-sig", errors="replace").splitlines()
    except OSError:
        return None
    return max((n for n, line in enumerate(lines, start=1) if line.split(";", 1)[0].strip()), default=1)


_SPAN = re.compile(r"line:?\s*(\d+),\s*col:?\s*(\d+)\s+to\s+line:?\s*(\d+),\s*col:?\s*(\d+)", re.IGNORECASE)


def _line_in_original(original: str | Path, copy: str | Path, text: str) -> str:
    """The line of the user's file holding what a message locates in our re-printed copy ("1": not found)."""
    span = _SPAN.search(text)
    try:
        copied = Path(copy).read_text(encoding="utf-8").splitlines()
        source = Path(original).read_text(encoding="utf-8-sig", errors="replace")
    except OSError:
        return "1"
    if span is None:
        return "1"
    first, start, last, end = (int(g) for g in span.groups())
    if not 1 <= first <= last <= len(copied):
        return "1"
    snippet = "\n".join(copied[first - 1:last])[start - 1:]
    snippet = snippet[: len(snippet) - (len(copied[last - 1]) - end)] if first == last else snippet
    words = re.findall(r"[()]|[^\s()]+", snippet)
    if not words:
        return "1"
    found = re.search(r"\s*".join(re.escape(w) for w in words), source, re.IGNORECASE)
    return str(source.count("\n", 0, found.start()) + 1) if found else "1"


_UNHANDLED = re.compile(r"^Not able to handle: \(\s*([^\s()]+)")
_INVALID = re.compile(r"^Found invalid expression: ([^\s()]+?)\.? ")


def _explain(text: str, domain: str | Path) -> str:
    """What UP's words mean, for the two it says most: a name no declaration has."""
    unhandled = _UNHANDLED.match(text)
    if unhandled:
        names = _declared_names(domain)  # None: the slip is in the domain itself, where UP says this of an
        name = unhandled.group(1).lower()  # expression headed by a name it does not know
        if names is None or name not in names:
            return f"'{name}' is no predicate or function of the domain: "
    invalid = _INVALID.match(text)
    if invalid:
        return f"'{invalid.group(1)}' is not declared (no object, constant or parameter has that name): "
    return ""


_ILL_FORMED = re.compile(r"'([^'\s(]+)\(([^)]*)\)' is not well-formed")


def _wrong_argument(text: str, domain: str | Path, problem: str | Path) -> str:
    """For UP's "'linked(hall, kitchen)' is not well-formed" in a problem: which argument is of a
    type the predicate does not take there ("" when that cannot be told)."""
    found = _ILL_FORMED.search(text)
    if found is None:
        return ""
    name, args = found.group(1), [a.strip() for a in found.group(2).split(",")]
    read, _ = _domain_alone(domain)  # it reads (else the domain would be the culprit)
    if read is None:
        return ""
    try:  # the predicate's slots; the problem's objects with their types
        slots = read.fluent(name).signature
        kinds = {o.name.lower(): {str(t) for t in o.type_tags} for o in pddl.parse_problem(str(problem)).objects}
    except Exception:
        return ""
    types = {t.name.lower(): t for t in read.user_types}
    for place, (arg, slot) in enumerate(zip(args, slots), start=1):
        kind = kinds.get(arg.lower())
        if kind and slot.type.is_user_type() and not any(_is_a(types.get(k.lower()), slot.type) for k in kind):
            return f"'{arg}' is a {' or '.join(sorted(kind))}, but '{name}' takes a {slot.type.name} as argument {place}: "
    return ""


def _is_a(kind, wanted) -> bool:
    """Whether a unified-planning type ``kind`` is ``wanted`` or one of its kinds (through its fathers)."""
    while kind is not None:
        if kind == wanted:
            return True
        kind = kind.father
    return False


def _declared_names(domain: str | Path) -> set[str] | None:
    """The predicates and functions of the domain, as UP reads it alone (None: it does not read)."""
    read, _ = _domain_alone(domain)
    return None if read is None else {fluent.name.lower() for fluent in read.fluents}


def _text(error: Exception) -> str:
    if isinstance(error, KeyError) and error.args:  # a name UP looked up and did not find
        return f"undeclared name '{error.args[0]}'"
    text = " ".join(str(error).split()) or type(error).__name__
    if match := _ALREADY.match(text):
        return (f"'{match.group(1)}' is already declared (in the domain, or earlier in this file): unified-planning, "
                "which every node reads the task with, keeps one name space for types, predicates, functions, "
                "actions and objects, where PDDL keeps several; rename one of the two")
    return _WRAPPED.sub(lambda m: m.group(3), text)


def _domain_error(domain: str | Path) -> Exception | None:
    """What UP says of the domain read without the problem (None: the domain reads fine)."""
    return _domain_alone(domain)[1]


def _domain_alone(domain: str | Path) -> tuple[Problem | None, Exception | None]:
    """The domain as UP reads it without a problem, or why it does not: read once per version of
    the file, though telling one slip asks up to three times."""
    try:
        version = Path(domain).stat().st_mtime_ns
    except OSError as error:
        return None, error
    return _read_alone(str(domain), version)


@functools.lru_cache(maxsize=4)
def _read_alone(domain: str, version: int) -> tuple[Problem | None, Exception | None]:
    from unified_planning.io import PDDLReader

    try:  # the shared environment: in one of its own, UP refuses a quantified effect's variable
        return PDDLReader().parse_problem(domain, None), None
    except Exception as error:
        return None, error


_ALREADY = re.compile(r"^Name (\S+) already defined")


def _line_of_name(path: str | Path, error: Exception, is_domain: bool) -> str:
    """For a message without a position, the line of the name it is about: the first mention of a
    name UP could not find, the second of a name declared twice (the first, if the other is in the
    other file)."""
    if isinstance(error, KeyError) and error.args and isinstance(error.args[0], str):
        name, nth = error.args[0], 1
    elif match := _ALREADY.match(str(error)):
        name, nth = match.group(1), 2 if is_domain else 1
    else:
        return "1"
    word = re.compile(rf"(?<![\w?-]){re.escape(name)}(?![\w-])", re.IGNORECASE)
    try:
        lines = Path(path).read_text(encoding="utf-8-sig", errors="replace").splitlines()
    except OSError:
        return "1"
    found = [str(n) for n, line in enumerate(lines, start=1) for _ in word.finditer(line.split(";", 1)[0])]
    return found[min(nth, len(found)) - 1] if found else "1"


def _is_type_at(path: str | Path, line: str, text: str) -> bool:
    """Whether the name in ``undeclared name 'x'`` follows a ``-`` on that line of the file: a type."""
    name = re.search(r"'(.*)'", text)
    try:
        source = Path(path).read_text(encoding="utf-8-sig", errors="replace").splitlines()[int(line) - 1]
    except (OSError, IndexError, ValueError):
        return False
    return bool(name and re.search(rf"-\s*{re.escape(name.group(1))}(?![\w-])", source, re.IGNORECASE))


def _cannot_execute(words: str) -> str:
    return (f"{words} cannot be executed: pelea runs one instantaneous action at a time (monitoring and the "
            f"simulated robot use unified-planning's sequential simulator); write the domain with (:action ...) only")


#: Constructs unified-planning's reader chokes on with a parser's message: (where one is, what to say).
_UNREAD = (
    (re.compile(r"\(\s*:derived(?![\w-])", re.IGNORECASE), _cannot_execute("derived predicates")),
    (re.compile(r"-\s*\(\s*either(?![\w-])", re.IGNORECASE),
     "'either' types are not read by unified-planning, which monitoring and the simulated robot use; "
     "give those types a common parent type, and use it instead"),
)


def _unread_construct(domain: str | Path, problem: str | Path) -> str | None:
    """For a pair that does not read, the construct the reader does not take, if one is there: a
    user told that, and where, rather than where the parser choked."""
    for pattern, words in _UNREAD:
        found = _first_line(domain, pattern) or _first_line(problem, pattern)
        if found is not None:
            return f"{found[0]}:{found[1]}: {words}"
    return None


_NAMES_DOMAIN = re.compile(r"\(\s*:domain\s+([^\s()]+)", re.IGNORECASE)


def domain_mismatch(domain: str | Path, problem: str | Path) -> tuple[str, str] | None:
    """(``PROBLEM:LINE``, what) when the problem names another domain than the domain file defines
    (planners plan it all the same: a warning, or a hint beside an error it may explain)."""
    try:
        defined = pddl_domain_name(Path(domain))
        text = Path(problem).read_text(encoding="utf-8-sig", errors="replace")
    except OSError:
        return None
    text = re.sub(r";[^\n]*", "", text)  # comments out, lines kept
    named = _NAMES_DOMAIN.search(text)
    if named is None or defined == named.group(1).lower():
        return None
    line = text.count("\n", 0, named.start()) + 1
    return f"{problem}:{line}", f"the problem is written for domain '{named.group(1)}', and {domain} defines domain '{defined}'"


def _swapped(domain: str | Path, problem: str | Path) -> str | None:
    """A problem given as the domain or a domain as the problem: say so, not what the parser choked on."""
    for path, wanted, flag in ((domain, "domain", "--domain"), (problem, "problem", "--problem")):
        try:
            match = _DEFINES.search(Path(path).read_text(encoding="utf-8-sig", errors="replace"))
        except OSError:
            continue
        if match and match.group(1).lower() != wanted:
            return (f"{path}:1: this is a PDDL {match.group(1).lower()}, given as the {wanted} "
                    f"({flag}); are --domain and --problem swapped?")
    return None


def _check_executable(read: Problem, domain: str | Path, problem: str | Path) -> None:
    """PddlInputError when monitoring and the simulated robot could not execute the task.

    Both apply one instantaneous action at a time with unified-planning's sequential
    simulator: a feature it cannot simulate (durative actions, processes, derived
    predicates...) would only show on the robot, as an action that always fails.
    """
    from unified_planning.engines.sequential_simulator import UPSequentialSimulator

    missing = set(read.kind.features) - set(UPSequentialSimulator.supported_kind().features)
    if not missing:
        return
    for words, features, keywords in _UNEXECUTABLE:
        found = _first_keyword(domain, keywords) or _first_keyword(problem, keywords) if missing & features else None
        if found is not None:
            path, line = found
            raise PddlInputError(f"{path}:{line}: {_cannot_execute(words)}")
    unset = _numbers_without_value(read) if "UNDEFINED_INITIAL_NUMERIC" in missing else []
    if unset:
        more = f" (and {len(unset) - 1} more)" if len(unset) > 1 else ""
        found = _first_keyword(problem, (":init",)) or (problem, 1)
        raise PddlInputError(f"{found[0]}:{found[1]}: {unset[0]} has no initial value{more}: monitoring and the "
                             f"simulated robot apply the actions to the state, and need every number the domain "
                             f"declares; give it one in (:init ...), like (= {unset[0]} 0)")
    names = describe_features(missing)
    raise PddlInputError(f"{domain}:1: this task cannot be executed: unified-planning's sequential simulator, "
                         f"which monitoring and the simulated robot use, does not support {names}")


def _numbers_without_value(read: Problem) -> list[str]:
    """The numeric fluents of the task, over its objects, that its initial state leaves undefined."""
    import itertools

    given = read.explicit_initial_values
    unset = []
    for fluent in read.fluents:
        numeric = fluent.type.is_int_type() or fluent.type.is_real_type()
        if not numeric or fluent in read.fluents_defaults:
            continue
        for objects in itertools.product(*(list(read.objects(p.type)) for p in fluent.signature)):
            if fluent(*objects) not in given:
                unset.append(f"({' '.join([fluent.name, *(o.name for o in objects)])})")
    return unset


_TIME = {"CONTINUOUS_TIME", "DISCRETE_TIME", "INTERMEDIATE_CONDITIONS_AND_EFFECTS", "EXTERNAL_CONDITIONS_AND_EFFECTS",
         "TIMED_EFFECTS", "TIMED_GOALS", "DURATION_INEQUALITIES", "SELF_OVERLAPPING", "INT_TYPE_DURATIONS",
         "REAL_TYPE_DURATIONS", "STATIC_FLUENTS_IN_DURATIONS", "FLUENTS_IN_DURATIONS"}
_UNEXECUTABLE = (
    ("processes and events (PDDL+)", {"PROCESSES", "EVENTS"}, (":process", ":event")),
    ("durative actions", _TIME, (":durative-action",)),
    ("timed initial literals", {"TIMED_EFFECTS"}, (":init",)),
    ("derived predicates", {"DERIVED_FLUENTS"}, (":derived",)),
)


def _first_keyword(path: str | Path, keywords: tuple[str, ...]) -> tuple[str | Path, int] | None:
    """The file and line of the first ``(keyword`` outside comments (a whole keyword: not ``(either-side``)."""
    return _first_line(path, re.compile(r"\(\s*(" + "|".join(re.escape(k) for k in keywords) + r")(?![\w-])",
                                        re.IGNORECASE))


def _first_line(path: str | Path, pattern: re.Pattern[str]) -> tuple[str | Path, int] | None:
    try:
        lines = Path(path).read_text(encoding="utf-8-sig", errors="replace").splitlines()
    except OSError:
        return None
    for number, line in enumerate(lines, start=1):
        if pattern.search(line.split(";", 1)[0]):
            return path, number
    return None


_DOMAIN_NAME = re.compile(r"\(\s*define\s*\(\s*domain\s+([^\s()]+)", re.IGNORECASE)


def pddl_domain_name(domain: Path) -> str:
    """The name a domain file declares (what a catalogue's ``domain:`` must say)."""
    match = _DOMAIN_NAME.search(domain.read_text(encoding="utf-8", errors="replace"))
    return match.group(1).lower() if match else domain.stem
