"""The text rosbag2 records a message type with: its ``.msg`` file, then every type it nests.

An MCAP file of ROS 2 messages carries, for each type, its definition in the
``ros2msg`` encoding: the type's own ``.msg`` text, then each nested type's text after
a line of 80 ``=`` and ``MSG: pkg/msg/Name``. The ``.msg`` files are installed with
every interface package (``share/<pkg>/msg/``, the wheels' and a built package's
alike); the nested types are read off the type itself, so nothing is parsed by hand.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from pelea_py.ros.interface_types import InterfaceError, import_type, nested_types

SEPARATOR = "=" * 80


def _prefixes() -> list[Path]:
    found = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return [*found, Path(sys.prefix)]


def msg_text(type_name: str) -> str:
    """The ``.msg`` file of ``pkg/msg/Name``, as installed (InterfaceError where no prefix has it)."""
    package, _, name = type_name.split("/")
    for prefix in _prefixes():
        path = prefix / "share" / package / "msg" / f"{name}.msg"
        if path.is_file():
            return path.read_text(encoding="utf-8")
    raise InterfaceError(f"type {type_name}: no {package}/msg/{name}.msg under {', '.join(map(str, _prefixes()))}")


def definition(type_name: str) -> str:
    """The ``ros2msg`` definition of a message type, its nested types after it, each once."""
    order: list[str] = []
    stack = [type_name]
    while stack:
        current = stack.pop(0)
        if current in order:
            continue
        order.append(current)
        stack += [nested for nested in nested_types(import_type(current)) if nested not in order]
    parts = [msg_text(type_name).rstrip("\n")]
    for nested in order[1:]:
        parts += [SEPARATOR, f"MSG: {nested}", msg_text(nested).rstrip("\n")]
    return "\n".join(parts) + "\n"
