"""highToLow and lowToHigh catalogues: plan actions to robot commands, readings to predicates.

Both are YAML files (docs/catalogues.md). An action or a reading the catalogue
does not list is translated by identity when the catalogue says
``default: identity`` (the default), so any PDDL domain runs unchanged.
"""

from __future__ import annotations

import string
from dataclasses import dataclass
from pathlib import Path

import yaml

from pelea_py.messages import Command, Reading, Step
from pelea_py.state import GroundAtom


class CatalogueError(ValueError):
    """A catalogue file that cannot be used, or an action/reading it cannot translate."""


def _load(path: str | Path | None) -> dict:
    if not path:
        return {}
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise CatalogueError(f"{path}: cannot read the catalogue: {exc}") from None
    if not isinstance(data, dict) or data.get("format", 1) != 1:
        raise CatalogueError(f"{path}: not a format-1 catalogue (see docs/catalogues.md)")
    if data.get("default", "identity") not in ("identity", "none"):
        raise CatalogueError(f"{path}: 'default' must be identity or none")
    return data


@dataclass(frozen=True)
class _CommandTemplate:
    command: str
    args: tuple[str, ...]


class HighToLow:
    """Translates a plan step into the low-level commands that perform it."""

    def __init__(self, path: str | Path | None = None) -> None:
        data = _load(path)
        self.identity = data.get("default", "identity") == "identity"
        self.actions: dict[str, tuple[list[str], list[_CommandTemplate]]] = {}
        for name, entry in (data.get("actions") or {}).items():
            try:
                params = [str(p) for p in entry.get("parameters", [])]
                commands = [_CommandTemplate(str(c["command"]), tuple(str(a) for a in c.get("args", [])))
                            for c in entry["commands"]]
            except (AttributeError, KeyError, TypeError):
                raise CatalogueError(f"{path}: action '{name}' needs 'parameters' and a list of 'commands'") from None
            self.actions[str(name)] = (params, commands)

    def translate(self, step: Step) -> list[Command]:
        if step.name not in self.actions:
            if not self.identity:
                raise CatalogueError(f"no highToLow mapping for action '{step.name}'")
            return [Command(step.name, list(step.args))]
        params, commands = self.actions[step.name]
        if len(params) != len(step.args):
            raise CatalogueError(f"action '{step.name}' has {len(step.args)} arguments, the catalogue expects {len(params)}")
        values = dict(zip(params, step.args))
        try:
            return [Command(c.command, [string.Formatter().vformat(a, (), values) for a in c.args]) for c in commands]
        except (KeyError, IndexError, ValueError) as exc:
            raise CatalogueError(f"action '{step.name}': bad argument template ({exc})") from None


class LowToHigh:
    """Translates sensor readings into the predicates they make true, and back (for the simulator)."""

    def __init__(self, path: str | Path | None = None) -> None:
        data = _load(path)
        self.identity = data.get("default", "identity") == "identity"
        self.by_predicate: dict[str, str] = {}
        for predicate, entry in (data.get("predicates") or {}).items():
            reading = entry.get("reading") if isinstance(entry, dict) else None
            if not isinstance(reading, str):
                raise CatalogueError(f"{path}: predicate '{predicate}' needs a 'reading' name")
            self.by_predicate[str(predicate)] = reading
        self.by_reading = {reading: predicate for predicate, reading in self.by_predicate.items()}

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
