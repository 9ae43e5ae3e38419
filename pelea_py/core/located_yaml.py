"""A YAML file read with the line of every key and item, so that each complaint names its line."""

from __future__ import annotations

from pathlib import Path

import yaml

from compiler import yaml_text
from pelea_py.errors import PeleaError


class LocatedYaml:
    """A YAML file's data and the line of each of its keys and items, for FILE:LINE messages; every
    error is ``error``'s, one line naming the file and the line (``what``: the file, as it is named)."""

    def __init__(self, path: str | Path, error: type[PeleaError], what: str) -> None:
        self.path = str(path)
        self.error_type = error
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise error(f"{path}:1: cannot read {what}: {getattr(exc, 'strerror', None) or exc}") from None
        try:
            node = yaml_text.compose(text)
            self.data = yaml_text.load(text)
        except yaml.MarkedYAMLError as exc:
            if exc.context and "flow" in exc.context and exc.context_mark:  # where the [ or { was opened
                raise error(f"{path}:{exc.context_mark.line + 1}: malformed YAML: a [ or {{ opened here is "
                            f"not closed ({exc.problem}); close it, or quote the text") from None
            mark = exc.problem_mark or exc.context_mark
            line = mark.line + 1 if mark else 1
            raise error(f"{path}:{line}: malformed YAML: {exc.problem or exc.context}; fix the indentation "
                        "or quote the text") from None
        except yaml.YAMLError as exc:
            raise error(f"{path}:1: malformed YAML: {exc}") from None
        self.lines: dict[tuple, int] = {}
        if node is not None:
            self._index(node, ())

    def _index(self, node: yaml.Node, path: tuple) -> None:
        self.lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                here = (*path, key.value)
                self.lines[here] = key.start_mark.line + 1
                self._index(value, here)
        elif isinstance(node, yaml.SequenceNode):
            for number, item in enumerate(node.value):
                self._index(item, (*path, number))

    def line(self, path: tuple) -> int:
        """The line of ``path``, or of the nearest enclosing key that has one."""
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path, 1)

    def error(self, path: tuple, message: str) -> PeleaError:
        return self.error_type(f"{self.path}:{self.line(path)}: {message}")

    def warning(self, path: tuple, message: str) -> str:
        return f"{self.path}:{self.line(path)}: warning: {message}"
