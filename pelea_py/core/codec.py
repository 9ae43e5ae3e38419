"""Payloads to JSON-ready values and back, checked field by field.

Every payload is a frozen dataclass (:mod:`pelea_py.core.payloads`); this module
turns any of them into plain values (:func:`to_plain`) and builds one back from
JSON with one strict reader per type (:func:`from_dict`): a value of the wrong
shape raises :class:`MessageError` with the path to the field that is wrong, so
a node or a memory never holds a malformed payload.
"""

from __future__ import annotations

import functools
import types
import typing
from collections.abc import Callable
from dataclasses import MISSING, fields, is_dataclass
from typing import Any

from pelea_py.errors import PeleaError

#: Larger payloads are refused before parsing, in one short log line: the largest message of a
#: session (a state or plan of an IPC problem of size 12) is a few tens of kilobytes.
MAX_BYTES = 512 * 1024


class MessageError(PeleaError, ValueError):
    """A payload that is not JSON, not ours, of another version, or of the wrong shape."""


def from_dict(kind: type, value: Any, where: str = "body") -> Any:
    """A payload read back from JSON (a node's memory), checked like a message body."""
    return _build(kind, value, where)


def _build(kind: Any, value: Any, where: str) -> Any:
    try:
        return _reader(kind)(value)
    except _Misfit as misfit:
        raise MessageError(f"{where}{misfit.path}: {misfit.what}") from None


class _Misfit(Exception):
    """A JSON value that does not fit its type; ``path`` (``.steps[2]``) grows as it goes up."""

    def __init__(self, what: str, path: str = "") -> None:
        super().__init__(what)
        self.what, self.path = what, path

    def at(self, step: str) -> _Misfit:
        self.path = step + self.path
        return self


@functools.cache
def _reader(kind: Any) -> Callable[[Any], Any]:
    """The function that checks a JSON value against ``kind`` and builds it: a payload type is looked
    at once, not at every message (a large state read field by field cost milliseconds)."""
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        (inner,) = [o for o in typing.get_args(kind) if o is not type(None)]
        return _optional_reader(_reader(inner))
    if origin is list:
        (inner,) = typing.get_args(kind)
        return _list_reader(_reader(inner))
    if is_dataclass(kind):
        return _dataclass_reader(kind)
    return _scalar_reader(kind)


def _optional_reader(inner: Callable[[Any], Any]) -> Callable[[Any], Any]:
    return lambda value: None if value is None else inner(value)


def _list_reader(inner: Callable[[Any], Any]) -> Callable[[Any], Any]:
    def read(value: Any) -> list:
        if type(value) is not list:
            raise _Misfit("expected a list")
        try:
            return [inner(item) for item in value]
        except _Misfit:
            for index, item in enumerate(value):  # the slow path, only to say which item
                try:
                    inner(item)
                except _Misfit as misfit:
                    raise misfit.at(f"[{index}]") from None
            raise
    return read


def _scalar_reader(kind: Any) -> Callable[[Any], Any]:
    # Exact types: JSON gives exactly these, and a bool is never taken for a number.
    accepted = (int, float) if kind is float else (kind,)
    name = getattr(kind, "__name__", str(kind))

    def read(value: Any) -> Any:
        if type(value) in accepted:
            return float(value) if kind is float else value
        raise _Misfit(f"expected {name}, got {type(value).__name__}")
    return read


def _dataclass_reader(kind: Any) -> Callable[[Any], Any]:
    hints = typing.get_type_hints(kind)
    shape = [(item.name, _reader(hints[item.name]), item.default is MISSING and item.default_factory is MISSING)
             for item in fields(kind)]
    names = frozenset(name for name, _, _ in shape)

    def read(value: Any) -> Any:
        if type(value) is not dict:
            raise _Misfit(f"expected an object for {kind.__name__}")
        if not names.issuperset(value):
            raise _Misfit(f"unknown field(s) {', '.join(sorted(set(value) - names))}")
        arguments = {}
        for name, reader, required in shape:  # in declaration order: the first misfit is the one told
            if name in value:
                try:
                    arguments[name] = reader(value[name])
                except _Misfit as misfit:
                    raise misfit.at(f".{name}") from None
            elif required:
                raise _Misfit(f"missing field '{name}'")
        return kind(**arguments)
    return read


def _scalar_list(value: Any) -> list:
    if isinstance(value, (str, bytes)):  # list("p1") would be ["p", "1"]: a wrong message, well formed
        raise MessageError(f"expected a list, got {type(value).__name__} {value!r:.40}")
    return list(value)


#: ``field(default=…, metadata={OMITTED_AT_DEFAULT: True})``: written only when it is not its default.
OMITTED_AT_DEFAULT = "omitted_at_default"


def to_plain(payload: Any) -> Any:
    """A payload as JSON-ready values (what :func:`dataclasses.asdict` gives, several times faster:
    the writer of each payload type is made once)."""
    kind: Any = type(payload)
    return _writer(kind)(payload)


@functools.cache
def _writer(kind: Any) -> Callable[[Any], Any]:
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        (inner,) = [o for o in typing.get_args(kind) if o is not type(None)]
        write_inner = _writer(inner)
        return lambda value: None if value is None else write_inner(value)
    if origin is list:
        (item_kind,) = typing.get_args(kind)
        if not is_dataclass(item_kind) and typing.get_origin(item_kind) is None:
            return _scalar_list  # a list of scalars: copied as it is
        write_item = _writer(item_kind)
        return lambda value: [write_item(item) for item in value]
    if is_dataclass(kind):
        hints = typing.get_type_hints(kind)
        writers = [(item.name, _writer(hints[item.name])) for item in fields(kind)]
        # A field added later with OMITTED_AT_DEFAULT stays off the wire at its default: the messages,
        # traces and memories written before it read the same, and say the same.
        quiet = {item.name: item.default for item in fields(kind) if item.metadata.get(OMITTED_AT_DEFAULT)}
        if not quiet:
            return lambda value: {name: write(getattr(value, name)) for name, write in writers}
        return lambda value: {name: write(getattr(value, name)) for name, write in writers
                              if name not in quiet or getattr(value, name) != quiet[name]}
    return lambda value: value


