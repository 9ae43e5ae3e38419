"""Every node parameter, its default and its type, in one place.

Nodes read their parameters through :meth:`PeleaNode.param`, which takes the
default from here; ``pelea run --set NODE.PARAM=VALUE`` is checked against the
same table, so a misspelled key is an error instead of a setting silently
ignored, and ``--set execution.action_timeout=5`` gives the node the float it
declares (ROS refuses an int for a double parameter).
"""

from __future__ import annotations

import math
from typing import Any

from pelea_py.errors import PeleaError

#: Parameters the launcher gives every node (not for ``--set``).
COMMON: dict[str, Any] = {"domain": "", "problem": "", "usecase": "", "memory_dir": "", "session": "", "secret_file": "",
                          "link_other_side": ""}  # a split run: the side whose heartbeats hold the node's clock

NODE_PARAMETERS: dict[str, dict[str, Any]] = {
    "sim_robot": {
        "driver": "sim",
        "catalogue": "",
        "command_duration": 0.1,
        "failure_probability": 0.0,
        "seed": 0,
        "fail_once": "",
        "delay_once": "",
        "clock": "",
        "sensor_period": 0.5,
        "robot_catalogue": "",  # the ros driver: how this robot performs each command (docs/robots.md)
        "server_wait": 10.0,  # the ros driver: seconds its action servers and topics have to appear
    },
    "low_to_high": {"catalogue": ""},
    "high_to_low": {"catalogue": ""},
    "execution": {"action_timeout": 10.0},
    "decision_support": {"planner": "auto", "planner_timeout": 60.0},
    "monitoring": {
        "max_replans": 20,
        "action_timeout": 10.0,
        "startup_wait": 20.0,
        "wait_for_nodes": "decision_support,execution,high_to_low,low_to_high,sim_robot",
        "start_file": "",
        "reannounce_period": 1.0,
        "stop_on_event": False,  # an event sensed mid-action stops it (pelea run --robot sets it)
    },
}


#: The values a number parameter may take: (lowest, highest, whether the lowest itself is allowed).
#: A negative duration or a probability of 2 would start a session that can only misbehave.
RANGES: dict[str, tuple[float, float, bool]] = {
    "command_duration": (0.0, math.inf, True),
    "failure_probability": (0.0, 1.0, True),
    "sensor_period": (0.0, math.inf, False),
    "server_wait": (0.0, math.inf, False),
    "action_timeout": (0.0, math.inf, False),
    "planner_timeout": (0.0, math.inf, False),
    "max_replans": (0.0, math.inf, True),
    "startup_wait": (0.0, math.inf, False),
    "reannounce_period": (0.0, math.inf, False),
}


class SettingError(PeleaError, ValueError):
    """A ``--set`` that names no parameter or gives a value of the wrong kind."""


def default(node: str, name: str) -> Any:
    """The declared default of one of ``node``'s parameters (KeyError: an undeclared one)."""
    table = NODE_PARAMETERS.get(node, {})
    return table[name] if name in table else COMMON[name]


def _declared(node: str, name: str) -> Any:
    """The default of a parameter ``--set`` may change; SettingError naming what there is if none."""
    if node not in NODE_PARAMETERS:
        raise SettingError(f"--set names unknown node '{node}' (nodes: {', '.join(NODE_PARAMETERS)})")
    table = NODE_PARAMETERS[node]
    if name not in table:
        raise SettingError(f"--set {node}.{name}: {node} has no parameter '{name}' "
                           f"(parameters: {', '.join(table)}; see docs/catalogues.md#node-parameters)")
    return table[name]


_WANTED = {bool: "true or false", float: "a number", int: "a whole number", str: "a text"}
_BOOLEANS = {"true": True, "yes": True, "on": True, "1": True, "false": False, "no": False, "off": False, "0": False}


def parse_setting(node: str, name: str, text: str) -> Any:
    """``--set NODE.NAME=TEXT``: the text read as the type the parameter's default has.

    Read by the declared type, not guessed from the text: ``5`` and ``1e1`` for a
    float parameter are 5.0 and 10.0 (ROS refuses an int for a double), ``010``
    for an int is ten, and a text parameter gets exactly what was typed (``yes``,
    ``1.50``, ``null``). SettingError, quoting the text as given, for anything else.
    """
    kind = type(_declared(node, name))
    value = text.strip()
    try:
        if kind is str:
            return text
        if kind is bool:
            return _BOOLEANS[value.lower()]
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(value)
        if kind is float:
            read: Any = number
        elif number.is_integer():
            read = int(number) if "." in value or "e" in value.lower() else int(value, 10)
        else:
            raise ValueError(value)
    except (KeyError, ValueError, OverflowError):
        raise SettingError(f"--set {node}.{name}={text}: {name} takes {_WANTED[kind]}") from None
    return _in_range(node, name, read, text)


def _in_range(node: str, name: str, number: Any, text: Any) -> Any:
    """``number`` if the parameter may take it; SettingError saying which numbers it takes."""
    if name not in RANGES:
        return number
    low, high, low_allowed = RANGES[name]
    if (number > low or (low_allowed and number == low)) and number <= high:
        return number
    above = f"from {low:g}" if low_allowed else f"above {low:g}"
    upto = f" to {high:g}" if math.isfinite(high) else ""
    raise SettingError(f"--set {node}.{name}={text}: {name} takes a number {above}{upto}")


def coerce(node: str, name: str, value: Any) -> Any:
    """``value`` (already typed, e.g. read from YAML) as the type the node declares for the
    parameter; SettingError if it is not one. A command line's text goes to :func:`parse_setting`."""
    kind = type(_declared(node, name))
    if kind is bool:
        if isinstance(value, bool):
            return value
    elif kind is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
            return _in_range(node, name, float(value), value)
    elif kind is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return _in_range(node, name, value, value)
    elif isinstance(value, (str, int, float)) and not isinstance(value, bool):
        return str(value)
    raise SettingError(f"--set {node}.{name}={value}: {name} takes {_WANTED[kind]}")
