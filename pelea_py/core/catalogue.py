"""highToLow and lowToHigh catalogues: plan actions to robot commands, readings to predicates.

Both are YAML files (docs/catalogues.md). An action or a reading the catalogue
does not list is translated by identity when the catalogue says
``default: identity`` (the default), so any PDDL domain runs unchanged.

A catalogue is checked against the use case before any node starts
(:func:`check_high_to_low`, :func:`check_low_to_high`): a misspelled action,
parameters in another order than the action's, a placeholder that names no
parameter would otherwise show only when that action runs, on the robot. Each
error names the file and line.
"""

from __future__ import annotations

import string
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from compiler.errors import did_you_mean
from pelea_py.core.located_yaml import LocatedYaml
from pelea_py.core.payloads import Command, Reading, Step
from pelea_py.core.state import GroundAtom
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.errors import PeleaError


class CatalogueError(PeleaError, ValueError):
    """A catalogue file that cannot be used, or an action/reading it cannot translate."""


HIGH_KEYS = ("format", "domain", "default", "actions")
LOW_KEYS = ("format", "domain", "default", "predicates")
DEFAULTS = ("identity", "none")


class _Located(LocatedYaml):
    """A catalogue's data and the line of each of its keys and items, for FILE:LINE messages."""

    def __init__(self, path: str | Path) -> None:
        super().__init__(path, CatalogueError, "the catalogue")


def _header(doc: _Located, keys: tuple[str, ...], section: str, info: UseCaseInfo | None) -> dict:
    data = doc.data
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise doc.error((), f"a catalogue is a mapping with the keys {', '.join(keys)} (see docs/catalogues.md)")
    for key in data:
        if key not in keys:
            raise doc.error((key,), f"unknown key '{key}'{did_you_mean(str(key), keys)} (keys: {', '.join(keys)})")
    if data.get("format", 1) != 1:
        raise doc.error(("format",), f"format {data['format']!r} is not known: this version reads format 1")
    if data.get("default", "identity") not in DEFAULTS:
        raise doc.error(("default",), f"default must be identity or none, not {data['default']!r}")
    domain = data.get("domain")
    if info is not None and domain is not None and str(domain) != info.name:
        raise doc.error(("domain",), f"this catalogue is for domain '{domain}', but the use case is '{info.name}'; "
                                     "use its own catalogue or fix domain:")
    entries = data.get(section) or {}
    if not isinstance(entries, dict):
        raise doc.error((section,), f"'{section}' is a mapping: one entry per name")
    return data


@dataclass(frozen=True)
class _CommandTemplate:
    command: str
    args: tuple[str, ...]
    robot: str = ""  # "{k}": the parameter naming the robot that performs it (several robots in one use case)


def _placeholders(template: str) -> list[str]:
    """The ``{name}`` fields of an argument; ValueError for a brace that is not one."""
    try:
        parts = list(string.Formatter().parse(template))
    except ValueError:
        raise ValueError(template) from None
    fields = []
    for _, field, spec, conversion in parts:
        if field is None:
            continue
        if not field or spec or conversion or not all(c.isalnum() or c in "-_" for c in field):
            raise ValueError(template)
        fields.append(field)
    return fields


class HighToLow:
    """Translates a plan step into the low-level commands that perform it."""

    def __init__(self, path: str | Path | None = None, info: UseCaseInfo | None = None) -> None:
        self.info = info
        self.warnings: list[str] = []
        self.actions: dict[str, tuple[list[str], list[_CommandTemplate]]] = {}
        self.identity = True
        if path:
            self._read(_Located(path))

    def _read(self, doc: _Located) -> None:
        data = _header(doc, HIGH_KEYS, "actions", self.info)
        self.identity = data.get("default", "identity") == "identity"
        for name, entry in (data.get("actions") or {}).items():
            self.actions[str(name)] = self._entry(doc, str(name), entry)
        if self.info is not None and self.info.actions:
            self._coverage(doc, data)

    def _entry(self, doc: _Located, name: str, entry: Any) -> tuple[list[str], list[_CommandTemplate]]:
        where = ("actions", name)
        info = self.info
        bookkeeping = info is not None and name in info.bookkeeping  # words when a phase restarts or resumes
        if info is not None and info.actions and name not in info.actions and not bookkeeping:
            raise doc.error(where, f"'{name}' is not an action of the use case{did_you_mean(name, info.actions)}")
        if not isinstance(entry, dict) or not isinstance(entry.get("commands"), list):
            raise doc.error(where, f"action '{name}' needs 'parameters' and a list of 'commands'")
        for key in entry:
            if key not in ("parameters", "commands"):
                raise doc.error((*where, key), f"unknown key '{key}' in action '{name}' (keys: parameters, commands)")
        params = entry.get("parameters", [])
        if not isinstance(params, list):
            raise doc.error((*where, "parameters"), f"'parameters' of '{name}' is a list, like [r, p]")
        params = [str(p) for p in params]
        if info is not None and name in info.actions:
            self._check_parameters(doc, name, params, list(info.actions[name].robot_parameters))
        elif bookkeeping:  # a restorer and the resume take no parameter
            self._check_parameters(doc, name, params, [])
        if not entry["commands"]:
            raise doc.error((*where, "commands"), f"action '{name}' lists no command, so the robot would do nothing; "
                                                  "give at least one")
        commands = []
        for number, command in enumerate(entry["commands"]):
            commands.append(self._command(doc, (*where, "commands", number), name, params, command))
        return params, commands

    @staticmethod
    def _check_parameters(doc: _Located, name: str, given: list[str], real: list[str]) -> None:
        if given == real:
            return
        where = ("actions", name, "parameters")
        expected = f"[{', '.join(real)}]"
        if sorted(given) == sorted(real):
            raise doc.error(where, f"the parameters of '{name}' are in another order: the action takes {expected}, in "
                                   "that order; list them so, or the robot gets one object for another")
        unknown = [p for p in given if p not in real]
        if unknown:
            raise doc.error(where, f"'{unknown[0]}' is not a parameter of '{name}', which takes {expected}"
                                   f"{did_you_mean(unknown[0], real)}")
        raise doc.error(where, f"'{name}' takes {len(real)} parameter(s) {expected}, the catalogue lists "
                               f"{len(given)}: list them all, in that order")

    @staticmethod
    def _command(doc: _Located, where: tuple, name: str, params: list[str], command: Any) -> _CommandTemplate:
        if not isinstance(command, dict) or not isinstance(command.get("command"), str) or not command["command"]:
            raise doc.error(where, f"each command of '{name}' is {{command: NAME, args: [...]}}")
        args = command.get("args", [])
        if not isinstance(args, list):
            raise doc.error((*where, "args"), f"'args' of a command of '{name}' is a list")
        for key in command:
            if key not in ("command", "args", "robot"):
                raise doc.error((*where, key), f"unknown key '{key}' in a command of '{name}' (keys: command, args, "
                                               "robot)")
        robot = str(command.get("robot", ""))
        if robot and (robot[:1] != "{" or robot[-1:] != "}" or robot[1:-1] not in params):
            raise doc.error((*where, "robot"), f"'robot' of a command of '{name}' names the parameter of the robot "
                                               f"that performs it, like \"{{r}}\" (parameters: {', '.join(params) or 'none'})")
        for arg in args:
            try:
                fields = _placeholders(str(arg))
            except ValueError:
                raise doc.error((*where, "args"), f"argument '{arg}' of a command of '{name}' has a brace that is "
                                                  "not a placeholder: write {name} with a parameter's name, or {{ "
                                                  "and }} for a brace") from None
            for field in fields:
                if field not in params:
                    raise doc.error((*where, "args"), f"placeholder {{{field}}} in a command of '{name}' names no "
                                                      f"parameter (parameters: {', '.join(params) or 'none'})"
                                                      f"{did_you_mean(field, params)}")
        return _CommandTemplate(command["command"], tuple(str(a) for a in args), robot)

    def _coverage(self, doc: _Located, data: dict) -> None:
        assert self.info is not None
        missing = [a for a in self.info.actions if a not in self.actions]
        if not missing:
            return
        if "default" not in data:
            self.warnings.append(doc.warning(("actions",), f"{', '.join(missing)} not listed: sent as one command "
                                             "named like the action; say 'default: identity' if that is meant"))
        elif not self.identity:
            raise doc.error(("default",), f"default: none, but '{missing[0]}' is not listed, so the robot could never "
                                          "perform it; add it, or say default: identity")

    def commands_sent(self) -> dict[str, int]:
        """Every command this catalogue can send the robot, with its number of arguments (what a robot
        catalogue must bind): the listed actions' commands, and each unlisted action as itself."""
        sent = {c.command: len(c.args) for _, commands in self.actions.values() for c in commands}
        if self.identity and self.info is not None:
            for name, spec in self.info.actions.items():
                if name not in self.actions and name not in self.info.bookkeeping:
                    sent.setdefault(name, len(spec.robot_parameters))
        return sent

    def is_bookkeeping(self, step: Step) -> bool:
        return self.info is not None and step.name in self.info.bookkeeping

    def translate(self, step: Step) -> list[Command]:
        """The robot's commands for one step; for the architecture's bookkeeping, the words the catalogue
        gives it (what the robot says when a phase restarts or the flow resumes), else none."""
        if self.is_bookkeeping(step) and step.name not in self.actions:
            return []
        args = self.info.robot_args(step.name, step.args) if self.info else list(step.args)
        if step.name not in self.actions:
            if not self.identity:
                raise CatalogueError(f"no highToLow mapping for action '{step.name}'")
            return [Command(step.name, args)]
        params, commands = self.actions[step.name]
        if len(params) != len(args):
            raise CatalogueError(f"action '{step.name}' has {len(args)} arguments, the catalogue expects {len(params)}")
        values = dict(zip(params, args))
        try:
            return [Command(c.command, [string.Formatter().vformat(a, (), values) for a in c.args],
                            values[c.robot[1:-1]] if c.robot else "") for c in commands]
        except (KeyError, IndexError, ValueError) as exc:
            raise CatalogueError(f"action '{step.name}': bad argument template ({exc})") from None


class LowToHigh:
    """Translates sensor readings into the predicates they make true, and back (for the simulator)."""

    def __init__(self, path: str | Path | None = None, info: UseCaseInfo | None = None) -> None:
        self.info = info
        self.warnings: list[str] = []
        self.by_predicate: dict[str, str] = {}
        self.identity = True
        if path:
            self._read(_Located(path))
        self.by_reading = {reading: predicate for predicate, reading in self.by_predicate.items()}

    def _read(self, doc: _Located) -> None:
        data = _header(doc, LOW_KEYS, "predicates", self.info)
        self.identity = data.get("default", "identity") == "identity"
        first_of: dict[str, str] = {}
        for predicate, entry in (data.get("predicates") or {}).items():
            predicate = str(predicate)
            reading = self._entry(doc, predicate, entry)
            if reading in first_of:
                raise doc.error(("predicates", predicate), f"reading '{reading}' already means '{first_of[reading]}'; "
                                                           "one reading can mean one predicate only")
            first_of[reading] = predicate
            self.by_predicate[predicate] = reading
        info = self.info
        if info is not None and info.predicates and not self.identity:
            unread = sorted(p for p in info.predicates if info.is_sensed(p) and p not in self.by_predicate)
            if unread:
                raise doc.error(("default",), f"default: none, but sensed predicate '{unread[0]}' is not listed, so "
                                              "the robot could never report it; add it, or say default: identity")

    def _entry(self, doc: _Located, predicate: str, entry: Any) -> str:
        where = ("predicates", predicate)
        info = self.info
        if info is not None and info.predicates:
            if predicate not in info.predicates:
                raise doc.error(where, f"'{predicate}' is not a predicate of the use case"
                                       f"{did_you_mean(predicate, info.predicates)}")
            if not info.is_sensed(predicate):
                raise doc.error(where, f"'{predicate}' is not sensed (the model marks it internal or static), so the "
                                       "robot never reports it: remove it, or mark it sensed in the model")
        if not isinstance(entry, dict) or not isinstance(entry.get("reading"), str) or not entry["reading"]:
            raise doc.error(where, f"predicate '{predicate}' needs a 'reading' name, like {{reading: tracker/seen}}")
        for key in entry:
            if key not in ("reading", "arity"):
                raise doc.error((*where, key), f"unknown key '{key}' in predicate '{predicate}' (keys: reading, arity)")
        if "arity" in entry and info is not None and predicate in info.predicates:
            if entry["arity"] != info.predicates[predicate]:
                raise doc.error((*where, "arity"), f"'{predicate}' takes {info.predicates[predicate]} argument(s), "
                                                   f"not {entry['arity']}")
        return entry["reading"]

    def to_atom(self, reading: Reading) -> GroundAtom | None:
        """The predicate a reading makes true; None for a reading this use case does not know."""
        predicate = self.by_reading.get(reading.reading)
        if predicate is None:
            if not self.identity or reading.reading in self.by_predicate:
                return None
            predicate = reading.reading
        return (predicate, *reading.args)

    def to_reading(self, atom: GroundAtom) -> Reading:
        name = self.by_predicate.get(atom[0], atom[0])
        return Reading(name, list(atom[1:]))


def check_catalogues(info: UseCaseInfo, high_to_low: Path | None, low_to_high: Path | None) -> list[str]:
    """Both catalogues read against the use case; raises CatalogueError, returns the warnings."""
    warnings = HighToLow(high_to_low, info).warnings if high_to_low else []
    if low_to_high:
        warnings += LowToHigh(low_to_high, info).warnings
    return warnings
