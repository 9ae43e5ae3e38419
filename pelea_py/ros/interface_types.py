"""ROS 2 interface types by name: imported, filled from plain data, read back as plain data, checked.

Any type importable in the Python environment works: the wheels' ``std_msgs``,
``sensor_msgs`` or ``test_msgs``, the project's ``pelea_skills``, or ``nav2_msgs`` and
``hri_msgs`` from a sourced ROS install. Every field is set through the type's own
description (``get_fields_and_field_types``), so a wrong field name or a value that
cannot be the field's type is one line naming both, before the robot is sent anything.
"""

from __future__ import annotations

import importlib
import re
from typing import Any

from pelea_py.core.robot_catalogue import Binding, RobotCatalogue, RobotCatalogueError, SensorRule, lookup
from pelea_py.errors import PeleaError

_INTEGERS = {"byte", "octet", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"}
_FLOATS = {"float", "double", "long double"}
_SEQUENCE = re.compile(r"^sequence<([^,>]+)(?:, *\d+)?>$")
_ARRAY = re.compile(r"^(.+)\[\d+\]$")


class InterfaceError(PeleaError, ValueError):
    """A type that is not there, a field it does not have, or a value that cannot be the field's."""


def import_type(name: str) -> Any:
    """The class ``pkg/action/Name`` or ``pkg/msg/Name`` names (InterfaceError naming what to install)."""
    package, kind, type_name = name.split("/")
    try:
        module = importlib.import_module(f"{package}.{kind}")
    except ImportError:
        raise InterfaceError(f"type {name}: no ROS 2 package '{package}' in this Python environment (build or "
                             "source the package that defines it)") from None
    if not hasattr(module, type_name):
        names = sorted(n for n in dir(module) if n[:1].isupper())
        raise InterfaceError(f"type {name}: package {package} has no {kind} '{type_name}' ({kind}s: {', '.join(names)})")
    return getattr(module, type_name)


def _element(field_type: str) -> str | None:
    """The element type of a sequence or array field; None for a single value."""
    for pattern in (_SEQUENCE, _ARRAY):
        match = pattern.match(field_type)
        if match:
            return match.group(1).strip()
    return None


def _message_class(field_type: str) -> Any:
    """The class of a nested message field (``std_msgs/Header`` or ``pkg/msg/Name``)."""
    package, *_, name = field_type.split("/")
    return import_type(f"{package}/msg/{name}")


def nested_types(message_class: Any) -> list[str]:
    """The message types ``message_class``'s fields hold (``pkg/msg/Name``), in field order, each once."""
    found: list[str] = []
    for kind in message_class.get_fields_and_field_types().values():
        inner = _element(kind) or kind
        if "/" in inner:
            package, *_, name = inner.split("/")
            if f"{package}/msg/{name}" not in found:
                found.append(f"{package}/msg/{name}")
    return found


def _scalar(field_type: str, value: Any, where: str) -> Any:
    base = field_type.split("<")[0]  # string<=10 is a bounded string
    try:
        if base in ("string", "wstring"):
            if isinstance(value, (dict, list)):
                raise ValueError
            return str(value)
        if base == "boolean":
            if isinstance(value, bool):
                return value
            if str(value).lower() in ("true", "false"):
                return str(value).lower() == "true"
            raise ValueError
        if base in _INTEGERS:
            if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
                raise ValueError
            return int(value)
        if base in _FLOATS:
            if isinstance(value, bool):
                raise ValueError
            return float(value)
    except (TypeError, ValueError):
        raise InterfaceError(f"{where}: {value!r} cannot be a {field_type}") from None
    raise InterfaceError(f"{where}: fields of type {field_type} cannot be set from a catalogue")


def fill(message: Any, values: dict[str, Any], where: str) -> Any:
    """Set ``message``'s fields from plain data (nested messages as mappings, sequences as lists)."""
    if not isinstance(values, dict):
        raise InterfaceError(f"{where}: a {type(message).__name__} is set from a mapping of its fields")
    types = message.get_fields_and_field_types()
    for name, value in values.items():
        here = f"{where}.{name}"
        if name not in types:
            raise InterfaceError(f"{here}: {type(message).__name__} has no field '{name}' (fields: {', '.join(types)})")
        setattr(message, name, _value(types[name], value, here))
    return message


def _value(field_type: str, value: Any, where: str) -> Any:
    element = _element(field_type)
    if element is not None:
        if not isinstance(value, list):
            raise InterfaceError(f"{where}: a {field_type} is set from a list")
        return [_value(element, item, f"{where}[{number}]") for number, item in enumerate(value)]
    if "/" in field_type:
        return fill(_message_class(field_type)(), value, where)
    return _scalar(field_type, value, where)


def plain(message: Any) -> Any:
    """A message as plain data (mappings, lists, numbers, strings), for the core's sensor rules."""
    if hasattr(message, "get_fields_and_field_types"):
        return {name: plain(getattr(message, name)) for name in message.get_fields_and_field_types()}
    if isinstance(message, (list, tuple)) or type(message).__name__ in ("ndarray", "array"):
        return [plain(item) for item in message]
    return message


def field_type(message_class: Any, path: str) -> str | None:
    """The type of the field at a dotted path of ``message_class`` (``item.`` steps into a list's element)."""
    current = message_class
    kind: str | None = None
    for part in path.split("."):
        if current is None:
            return None
        types = current.get_fields_and_field_types()
        if part not in types:
            return None
        kind = types[part]
        inner = _element(kind) or kind
        current = _message_class(inner) if "/" in inner else None
    return kind


# -- the robot catalogue against the types ---------------------------------------------------
def check_binding(catalogue: RobotCatalogue, binding: Binding) -> None:
    """The binding's type exists and its goal (message) fills from sample arguments."""
    key = "type"
    try:
        kind = import_type(binding.type)
        key = "goal" if binding.kind == "action" else "message"
        target = kind.Goal() if binding.kind == "action" else kind()
        for sample in _samples(binding):
            try:
                fill(target, binding.values(sample), binding.command)
            except InterfaceError as error:
                used = ", ".join(f"{name} = {value}" for name, value in zip(binding.args, sample)
                                 if name in binding.tables)
                raise InterfaceError(f"{error} (with {used} from its values)" if used else str(error)) from None
        read = {"succeeded": binding.succeeded["field"] if binding.succeeded else "", "reason": binding.reason}
        for key in (k for k, result_field in read.items() if result_field):
            if field_type(kind.Result, read[key]) is None:
                raise InterfaceError(f"the result of {binding.type} has no field '{read[key]}' (fields: "
                                     f"{', '.join(kind.Result.get_fields_and_field_types())})")
        key = "done"
        if binding.done.get("type"):
            import_type(binding.done["type"])
    except InterfaceError as error:
        raise catalogue.error_at(binding.line_of(key), f"command '{binding.command}': {error}") from None


def _samples(binding: Binding) -> list[list[str]]:
    """Arguments that between them use every entry of every ``values`` table once."""
    first = binding.sample()
    samples = [first]
    for number, name in enumerate(binding.args):
        for entry in list(binding.tables.get(name, {}))[1:]:
            samples.append([*first[:number], entry, *first[number + 1:]])
    return samples


def check_rule(catalogue: RobotCatalogue, rule: SensorRule) -> None:
    """The rule's type exists and has the fields the rule reads."""
    key = "type"
    try:
        kind = import_type(rule.type)
        key = "path"
        found = field_type(kind, rule.path)
        if found is None:
            raise InterfaceError(f"{rule.type} has no field '{rule.path}' "
                                 f"(fields: {', '.join(kind.get_fields_and_field_types())})")
        if rule.mode != "when" and _element(found) is None:
            raise InterfaceError(f"field '{rule.path}' of {rule.type} is a {found}, not a list")
        key = "args"
        for arg in rule.args:
            for name in re.findall(r"\{item\.([A-Za-z0-9_.]+)\}", arg):
                element = _element(found) or ""
                if "/" not in element or field_type(_message_class(element), name) is None:
                    raise InterfaceError(f"the items of '{rule.path}' ({element}) have no field '{name}'")
    except InterfaceError as error:
        raise catalogue.error_at(rule.line_of(key), f"sensor rule on {rule.topic}: {error}") from None


def check_catalogue(catalogue: RobotCatalogue) -> None:
    """Every type the robot catalogue names is importable and has the fields it fills or reads."""
    for binding in catalogue.bindings.values():
        check_binding(catalogue, binding)
    for rule in catalogue.sensors:
        check_rule(catalogue, rule)


def load_checked(path: str) -> RobotCatalogue:
    """A robot catalogue read and checked against its types (RobotCatalogueError: FILE:LINE, one line)."""
    catalogue = RobotCatalogue(path)
    check_catalogue(catalogue)
    return catalogue


__all__ = ["InterfaceError", "RobotCatalogueError", "check_catalogue", "fill", "import_type", "load_checked",
           "lookup", "plain"]
