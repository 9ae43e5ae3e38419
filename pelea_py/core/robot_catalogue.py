"""The robot catalogue: how one robot performs each low-level command, and what its typed topics mean.

highToLow's catalogue says what the robot does for a plan action in the robot's own
vocabulary (``say "Hello, p1!"``, ``navigate gym``); the robot catalogue says how
*this* robot does each command — a ROS 2 action (server name, type, the goal's fields
filled from the command's arguments) or a topic (name, type, message, and the rule
that says when it is done) — and which readings its sensor topics give (a person
id in a tracked list, one gone from it, a field below a threshold). A TIAGo and a NAO
share the highToLow catalogue and have a robot catalogue each.

This module reads the file (every complaint at its line) and decides, on plain data,
the goal values of a command and the readings of a message; the ROS ring
(:mod:`pelea_py.ros.interface_types`, :mod:`pelea_py.ros.skills_driver`) turns them into
typed messages and back.
"""

from __future__ import annotations

import re
import string
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from pelea_py.core.located_yaml import LocatedYaml
from pelea_py.core.payloads import Reading
from pelea_py.errors import PeleaError

KEYS = ("format", "robot", "robots", "commands", "sensors")
#: In an action, topic or sensor topic name: the step's robot (one of ``robots:``), for several robots in one use case.
ROBOT = "{robot}"
ACTION_KEYS = ("args", "action", "type", "goal", "values", "succeeded", "reason")
TOPIC_KEYS = ("args", "topic", "type", "message", "values", "done")
SENSOR_KEYS = ("topic", "type", "each", "gone", "when", "reading", "args")
CONDITIONS = ("below", "above", "equals")
#: ``pkg/action/Name`` or ``pkg/msg/Name``: the way ROS 2 names an interface type.
TYPE_NAME = re.compile(r"^[a-z][a-z0-9_]*/(action|msg)/[A-Z][A-Za-z0-9]*$")
#: A ROS 2 topic or action name (absolute or relative): letters, digits, underscores, slashes.
ROS_NAME = re.compile(r"^/?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")


class RobotCatalogueError(PeleaError, ValueError):
    """A robot catalogue that cannot be used: FILE:LINE and what to do, in one line."""


@dataclass(frozen=True)
class Template:
    """A value of a goal or message field: literal data, where ``{name}`` in a string is a command argument."""

    value: Any

    def fill(self, arguments: dict[str, Any]) -> Any:
        return _fill(self.value, arguments)

    def names(self) -> set[str]:
        return _names(self.value)


def _fill(value: Any, arguments: dict[str, Any]) -> Any:
    if isinstance(value, str):
        whole = re.fullmatch(r"\{([A-Za-z_][A-Za-z0-9_]*)\}", value)
        if whole and not isinstance(arguments.get(whole.group(1)), str):  # a looked-up value: data, not text
            return arguments[whole.group(1)]
        return value.format_map(arguments)
    if isinstance(value, list):
        return [_fill(item, arguments) for item in value]
    if isinstance(value, dict):
        return {key: _fill(item, arguments) for key, item in value.items()}
    return value


def _names(value: Any) -> set[str]:
    if isinstance(value, str):
        return {name for _, name, _, _ in string.Formatter().parse(value) if name is not None}
    if isinstance(value, list):
        return set().union(*(_names(item) for item in value)) if value else set()
    if isinstance(value, dict):
        return set().union(*(_names(item) for item in value.values())) if value else set()
    return set()


@dataclass(frozen=True)
class Binding:
    """How the robot performs one command: an action goal, or a message on a topic."""

    command: str
    args: tuple[str, ...]
    kind: str  # "action" | "topic"
    name: str  # the action server's or the topic's name
    type: str  # pkg/action/Name or pkg/msg/Name
    fields: Template  # the goal's (or message's) fields
    line: int
    succeeded: dict[str, Any] | None = None  # an action result's rule: {field, equals}
    reason: str = ""  # the result field with the server's own words
    done: dict[str, Any] = field(default_factory=dict)  # a topic command: {after: s} | {topic, type} | {} (sent)
    lines: dict[str, int] = field(default_factory=dict)  # the line of each of its keys
    tables: dict[str, dict[str, Any]] = field(default_factory=dict)  # argument -> its value -> data (values:)

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)

    @property
    def per_robot(self) -> bool:
        """Whether each robot has its own server (or topic) for this command: ``/{robot}/skill/say``."""
        return ROBOT in self.name

    def name_for(self, robot: str) -> str:
        return self.name.replace(ROBOT, robot)

    def arguments(self, values: list[str]) -> dict[str, Any]:
        """The command's arguments by name, each through its ``values`` table if it has one (a place name
        to a pose); ValueError when their number is not the binding's, or a value has no entry."""
        if len(values) != len(self.args):
            raise ValueError(f"command '{self.command}' takes {len(self.args)} argument(s) "
                             f"({', '.join(self.args) or 'none'}), got {len(values)}: {values}")
        named: dict[str, Any] = dict(zip(self.args, values))
        for name, table in self.tables.items():
            if named[name] not in table:
                raise ValueError(f"command '{self.command}': {name} '{named[name]}' has no entry in its values "
                                 f"(entries: {', '.join(sorted(table))})")
            named[name] = table[named[name]]
        return named

    def sample(self) -> list[str]:
        """Arguments to check the goal with: a table's first entry, else a text that is also a number."""
        return [next(iter(self.tables[name])) if name in self.tables else f"0{n}" for n, name in enumerate(self.args)]

    def values(self, values: list[str]) -> Any:
        """The goal's (or message's) field values for one command, as plain data."""
        return self.fields.fill(self.arguments(values))


@dataclass(frozen=True)
class SensorRule:
    """Readings from one typed topic: each item of a list field, each item gone from it, or a condition."""

    topic: str
    type: str
    mode: str  # "each" | "gone" | "when"
    path: str  # the list field (each, gone) or the compared field (when)
    condition: dict[str, Any]  # when: {below|above|equals: value}; each/gone: optional item condition
    reading: str
    args: tuple[str, ...]
    line: int
    lines: dict[str, int] = field(default_factory=dict)  # the line of each of its keys

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)

    def readings(self, message: dict[str, Any], seen: set[str]) -> list[Reading]:
        """This rule's readings of ``message`` (plain data); ``seen``: the items ever listed (gone's memory)."""
        if self.mode == "when":
            return [self._reading({})] if _holds(lookup(message, self.path), self.condition) else []
        items = lookup(message, self.path)
        if not isinstance(items, list):
            return []
        if self.mode == "each":
            return [self._reading({"item": item}) for item in items]
        present = {str(item) for item in items}
        seen |= present
        return [self._reading({"item": item}) for item in sorted(seen - present)]

    def _reading(self, scope: dict[str, Any]) -> Reading:
        return Reading(self.reading, [_render(arg, scope) for arg in self.args])


def lookup(data: Any, path: str) -> Any:
    """The value at a dotted field path (``header.stamp.sec``, ``item.zone``); None where there is none."""
    for part in path.split(".") if path else []:
        if isinstance(data, dict) and part in data:
            data = data[part]
        else:
            return None
    return data


def _render(template: str, scope: dict[str, Any]) -> str:
    """A reading's argument: ``{item}`` or ``{item.zone}`` from the matched item, the rest as written."""
    return re.sub(r"\{([A-Za-z_][A-Za-z0-9_.]*)\}", lambda m: str(lookup(scope, m.group(1))), template)


def _holds(value: Any, condition: dict[str, Any]) -> bool:
    if value is None:
        return False
    try:
        if "below" in condition:
            return float(value) < float(condition["below"])
        if "above" in condition:
            return float(value) > float(condition["above"])
    except (TypeError, ValueError):
        return False
    expected = condition.get("equals")
    return bool(value == expected or str(value).lower() == str(expected).lower())


class RobotCatalogue:
    """A robot catalogue file read and checked against itself (the ROS ring checks it against the types)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        self.doc = LocatedYaml(path, RobotCatalogueError, "the robot catalogue")
        data = self.doc.data if self.doc.data is not None else {}
        if not isinstance(data, dict):
            raise self.doc.error((), f"a robot catalogue is a mapping with the keys {', '.join(KEYS)} "
                                     "(see docs/robots.md)")
        self._keys(data, (), KEYS, "the robot catalogue")
        if data.get("format", 1) != 1:
            raise self.doc.error(("format",), f"format {data['format']!r} is not known: this version reads format 1")
        self.robot = str(data.get("robot", ""))
        self.robots = self._robots(data.get("robots", []))
        commands = data.get("commands") or {}
        if not isinstance(commands, dict) or not commands:
            raise self.doc.error(("commands",), "'commands' is a mapping with one entry per robot command, "
                                                "each an action or a topic (see docs/robots.md)")
        self.bindings = {str(name): self._binding(str(name), entry) for name, entry in commands.items()}
        sensors = data.get("sensors") or []
        if not isinstance(sensors, list):
            raise self.doc.error(("sensors",), "'sensors' is a list of rules, each with topic, type and reading")
        self.sensors = [each for number, rule in enumerate(sensors) for each in self._rules(number, rule)]

    # -- reading -------------------------------------------------------------------------
    def _robots(self, robots: Any) -> list[str]:
        if not isinstance(robots, list) or not all(isinstance(r, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", r)
                                                   for r in robots):
            raise self.doc.error(("robots",), "'robots' lists the problem's robots whose servers are under their own "
                                              "name, like [nao, tiago] (letters, digits and _, as in ROS names)")
        return list(robots)

    def _per_robot(self, where: tuple, key: str, name: str) -> None:
        if ROBOT in name and not self.robots:
            raise self.doc.error((*where, key), f"{key} {name} is per robot: list the robots, like robots: [nao, tiago]")

    def _rules(self, number: int, rule: Any) -> list[SensorRule]:
        """A sensor rule, once per robot when its topic is per robot (``/{robot}/humans/persons/tracked``)."""
        found = self._rule(number, rule)
        if ROBOT not in found.topic:
            if any(ROBOT in arg for arg in found.args):
                raise self.doc.error(("sensors", number, "args"), "{robot} in a reading's args needs a topic per "
                                                                  "robot, like /{robot}/humans/persons/tracked")
            return [found]
        self._per_robot(("sensors", number), "topic", found.topic)
        return [replace(found, topic=found.topic.replace(ROBOT, robot),
                        args=tuple(arg.replace(ROBOT, robot) for arg in found.args)) for robot in self.robots]
    def _keys(self, entry: dict, where: tuple, allowed: tuple[str, ...], what: str) -> None:
        for key in entry:
            if key not in allowed:
                raise self.doc.error((*where, key), f"unknown key '{key}' in {what} (keys: {', '.join(allowed)})")

    def _type(self, where: tuple, entry: dict, kind: str) -> str:
        name = entry.get("type")
        if not isinstance(name, str) or not TYPE_NAME.match(name) or f"/{kind}/" not in name:
            example = "my_robot_skills/action/Say" if kind == "action" else "std_msgs/msg/String"
            raise self.doc.error((*where, "type"), f"type {name!r} is not a ROS 2 {kind} type name like {example}")
        return name

    def _ros_name(self, where: tuple, value: Any, key: str) -> str:
        if not isinstance(value, str) or not ROS_NAME.match(value.replace(ROBOT, "robot")):
            raise self.doc.error((*where, key), f"{key} {value!r} is not a ROS 2 name (letters, digits, _ and /, "
                                                "like /skill/say)")
        return value

    def _binding(self, name: str, entry: Any) -> Binding:
        where = ("commands", name)
        if not isinstance(entry, dict) or ("action" in entry) == ("topic" in entry):
            raise self.doc.error(where, f"command '{name}' is either an action (action, type, goal) or a topic "
                                        "(topic, type, message, done)")
        kind = "action" if "action" in entry else "topic"
        self._keys(entry, where, ACTION_KEYS if kind == "action" else TOPIC_KEYS, f"command '{name}'")
        args = entry.get("args", [])
        if not isinstance(args, list) or not all(isinstance(a, str) and a.isidentifier() for a in args):
            raise self.doc.error((*where, "args"), f"'args' of '{name}' names the command's arguments in order, "
                                                   "like [text] or [person, pose]")
        body_key = "goal" if kind == "action" else "message"
        body = entry.get(body_key, {})
        if not isinstance(body, dict):
            raise self.doc.error((*where, body_key), f"'{body_key}' of '{name}' maps field names to values")
        fields = Template(body)
        try:
            unknown = fields.names() - set(args)
        except ValueError as error:
            raise self.doc.error((*where, body_key), f"a brace in '{name}' is not a {{argument}}: {error}") from None
        if unknown:
            raise self.doc.error((*where, body_key), f"'{name}' uses {{{sorted(unknown)[0]}}}, which is not one of "
                                                     f"its args ({', '.join(args) or 'none'}); add it to args")
        type_name = self._type(where, entry, "action" if kind == "action" else "msg")
        self._per_robot(where, kind, str(entry[kind]))
        return Binding(name, tuple(args), kind, self._ros_name(where, entry[kind], kind), type_name, fields,
                       self.doc.line(where), succeeded=self._succeeded(where, entry),
                       reason=self._field_name(where, entry, "reason"), done=self._done(where, entry, kind),
                       lines=self._lines(where, entry), tables=self._tables(where, entry, args))

    def _tables(self, where: tuple, entry: dict, args: list[str]) -> dict[str, dict[str, Any]]:
        tables = entry.get("values", {})
        if not isinstance(tables, dict) or not all(isinstance(t, dict) and t for t in tables.values()):
            raise self.doc.error((*where, "values"), "'values' maps an argument to a table of its values, like "
                                                     "{place: {gym: {x: 2.0, y: 1.5}}}")
        for name in tables:
            if name not in args:
                raise self.doc.error((*where, "values", name), f"values of '{name}', which is not one of the "
                                                               f"command's args ({', '.join(args) or 'none'})")
        return {str(name): {str(key): value for key, value in table.items()} for name, table in tables.items()}

    def _field_name(self, where: tuple, entry: dict, key: str) -> str:
        value = entry.get(key, "")
        if not isinstance(value, str):
            raise self.doc.error((*where, key), f"'{key}' names a field of the result, like error_msg")
        return value

    def _succeeded(self, where: tuple, entry: dict) -> dict[str, Any] | None:
        rule = entry.get("succeeded")
        if rule is None:
            return None
        if not isinstance(rule, dict) or set(rule) != {"field", "equals"}:
            raise self.doc.error((*where, "succeeded"), "'succeeded' is {field: a result field, equals: its value "
                                                        "when the action succeeded}, like {field: error_code, equals: 0}")
        return dict(rule)

    def _done(self, where: tuple, entry: dict, kind: str) -> dict[str, Any]:
        if kind == "action":
            return {}
        done = entry.get("done", "sent")
        if done == "sent":
            return {}
        if isinstance(done, dict) and set(done) == {"after"} and isinstance(done["after"], (int, float)) \
                and done["after"] >= 0:
            return {"after": float(done["after"])}
        if isinstance(done, dict) and set(done) == {"topic", "type"}:
            self._ros_name((*where, "done"), done["topic"], "topic")
            self._type((*where, "done"), done, "msg")
            return dict(done)
        raise self.doc.error((*where, "done"), "'done' says when a topic command has ended: sent (at once), "
                                               "{after: SECONDS}, or {topic: NAME, type: pkg/msg/Name} (its next message)")

    def _rule(self, number: int, rule: Any) -> SensorRule:
        where = ("sensors", number)
        if not isinstance(rule, dict):
            raise self.doc.error(where, "a sensor rule is a mapping with topic, type, one of each/gone/when, and reading")
        self._keys(rule, where, SENSOR_KEYS, "a sensor rule")
        modes = [mode for mode in ("each", "gone", "when") if mode in rule]
        if len(modes) != 1:
            raise self.doc.error(where, "a sensor rule has one of: each: LIST_FIELD (a reading per item), gone: "
                                        "LIST_FIELD (per item no longer listed), when: {field: F, below|above|equals: V}")
        mode = modes[0]
        path, condition = self._mode(where, mode, rule[mode])
        reading = rule.get("reading")
        if not isinstance(reading, str) or not reading:
            raise self.doc.error((*where, "reading"), "'reading' names the reading the rule gives, like "
                                                      "person-tracker/detected (lowToHigh maps it to a predicate)")
        args = rule.get("args", [])
        if not isinstance(args, list):
            raise self.doc.error((*where, "args"), "'args' of a reading is a list, like [nao, \"{item}\"]")
        if mode == "when" and any("{" in str(arg).replace(ROBOT, "") for arg in args):
            raise self.doc.error((*where, "args"), "a when: rule has no item: its args are written out, like [nao]")
        return SensorRule(self._ros_name(where, rule.get("topic"), "topic"), self._type(where, rule, "msg"), mode,
                          path, condition, reading, tuple(str(arg) for arg in args), self.doc.line(where),
                          self._lines(where, {**rule, "path": mode}))

    def _lines(self, where: tuple, entry: dict) -> dict[str, int]:
        lines = {str(key): self.doc.line((*where, key)) for key in entry}
        if "path" in entry:  # a rule's list or compared field: the line of its each/gone/when
            lines["path"] = lines.get(str(entry["path"]), self.doc.line(where))
        return lines

    def _mode(self, where: tuple, mode: str, value: Any) -> tuple[str, dict[str, Any]]:
        if mode in ("each", "gone"):
            if not isinstance(value, str) or not value:
                raise self.doc.error((*where, mode), f"'{mode}' names a list field of the message, like ids")
            return value, {}
        if not isinstance(value, dict) or "field" not in value or len(set(value) & set(CONDITIONS)) != 1 \
                or len(value) != 2:
            raise self.doc.error((*where, mode), "'when' is {field: F, below: V}, {field: F, above: V} or "
                                                 "{field: F, equals: V}")
        condition = {key: item for key, item in value.items() if key != "field"}
        if ("below" in condition or "above" in condition) and not isinstance(next(iter(condition.values())),
                                                                              (int, float)):
            raise self.doc.error((*where, mode), "below and above compare with a number")
        return str(value["field"]), condition

    # -- use -------------------------------------------------------------------------------
    def binding(self, command: str) -> Binding:
        if command not in self.bindings:
            raise ValueError(f"the robot catalogue {self.path} has no command '{command}' "
                             f"(commands: {', '.join(sorted(self.bindings))})")
        return self.bindings[command]

    def check_commands(self, commands: dict[str, int]) -> None:
        """Every command highToLow can send (name -> its number of arguments) is bound, with that many."""
        for name, count in sorted(commands.items()):
            if name not in self.bindings:
                raise self.doc.error(("commands",), f"command '{name}' (sent by highToLow) has no entry here; "
                                                    "add it as an action or a topic")
            binding = self.bindings[name]
            if len(binding.args) != count:
                raise self.doc.error(("commands", name, "args"), f"highToLow sends '{name}' with {count} "
                                                                 f"argument(s); args lists {len(binding.args)}")

    def error_at(self, line: int, message: str) -> RobotCatalogueError:
        return RobotCatalogueError(f"{self.path}:{line}: {message}")
