"""Every payload the nodes exchange: typed dataclasses, JSON in ``std_msgs/String``.

The PyPI ROS wheels cannot build custom interface packages, so payloads travel
as JSON. Keeping all of them here, with one strict decoder, means a node never
sees a malformed message: :func:`decode` raises :class:`MessageError` and the
node logs and drops it. Every envelope carries the schema version, the session
id and a per-publisher sequence number.
"""

from __future__ import annotations

import functools
import json
import time
import types
import typing
from dataclasses import MISSING, asdict, dataclass, field, fields, is_dataclass
from typing import Any

from pelea_py.state import GroundAtom, WorldState

SCHEMA_VERSION = 1
#: Larger payloads are refused before parsing, in one short log line: the largest message of a
#: session (a state or plan of an IPC problem of size 12) is a few tens of kilobytes.
MAX_BYTES = 512 * 1024


class MessageError(ValueError):
    """A payload that is not JSON, not ours, of another version, or of the wrong shape."""


@dataclass(frozen=True)
class Step:
    """One ground action of a plan: ``greet-patient nao p1``."""

    name: str
    args: list[str]

    def text(self) -> str:
        return f"({' '.join([self.name, *self.args])})"


@dataclass(frozen=True)
class FluentValue:
    fluent: list[str]
    value: float


@dataclass(frozen=True)
class StateSnapshot:
    """True ground atoms (everything else false) and numeric values."""

    facts: list[list[str]] = field(default_factory=list)
    values: list[FluentValue] = field(default_factory=list)


@dataclass(frozen=True)
class ReplanRequest:
    """Monitoring asks decision support for a plan from ``state``."""

    request_id: int
    reason: str
    state: StateSnapshot


@dataclass(frozen=True)
class Plan:
    """Decision support's answer; ``steps`` is empty when no plan exists."""

    plan_id: int
    request_id: int
    status: str  # "solved" | "no-plan" | "error"
    steps: list[Step]
    engine: str
    planning_seconds: float
    message: str = ""


@dataclass(frozen=True)
class Status:
    """Monitoring's word on the session; execution dispatches what it authorizes."""

    phase: str  # "starting" | "planning" | "executing" | "finished"
    plan_id: int
    next_index: int
    replans: int
    outcome: str = ""  # "goal-reached" | "no-plan" | "gave-up" | "rejected" when finished
    message: str = ""


@dataclass(frozen=True)
class ActionDispatch:
    """Execution sends one plan action towards the robot."""

    dispatch_id: str
    plan_id: int
    index: int
    step: Step


@dataclass(frozen=True)
class ActionResult:
    """How a dispatched action ended, with what the sensors saw right after it."""

    dispatch_id: str
    plan_id: int
    index: int
    step: Step
    status: str  # "succeeded" | "failed" | "timeout" | "rejected" (fails the same way every time)
    message: str = ""
    sensed: StateSnapshot | None = None


@dataclass(frozen=True)
class ExpectedState:
    """What monitoring predicts after the next action, for introspection."""

    plan_id: int
    index: int
    facts: list[list[str]]


@dataclass(frozen=True)
class Command:
    command: str
    args: list[str]


@dataclass(frozen=True)
class RobotCommand:
    """highToLow's translation of one action: low-level commands run in order."""

    dispatch_id: str
    step: Step
    commands: list[Command]


@dataclass(frozen=True)
class Reading:
    """One sensor reading: ``person-tracker/detected nao p1``."""

    reading: str
    args: list[str]


@dataclass(frozen=True)
class SensorReadings:
    """Everything the robot's sensors report now (a reading not listed is false)."""

    readings: list[Reading]


@dataclass(frozen=True)
class RobotFeedback:
    """The robot's report on a command batch, with its sensor readings at the end."""

    dispatch_id: str
    step: Step
    status: str  # "succeeded" | "failed"
    message: str
    readings: list[Reading]


@dataclass(frozen=True)
class RobotEvent:
    """An exogenous event for the simulated robot: ``patient-left p1``."""

    name: str
    args: list[str]


#: Topic name -> payload type. The architecture's wiring in one table (DESIGN.md §2).
TOPICS: dict[str, type] = {
    "/pelea/replan_request": ReplanRequest,
    "/pelea/plan": Plan,
    "/pelea/status": Status,
    "/pelea/action_dispatch": ActionDispatch,
    "/pelea/action_result": ActionResult,
    "/pelea/state": StateSnapshot,
    "/pelea/expected_state": ExpectedState,
    "/robot/command": RobotCommand,
    "/robot/sensors": SensorReadings,
    "/robot/feedback": RobotFeedback,
    "/robot/events": RobotEvent,
}


def encode(payload: Any, session: str, seq: int) -> str:
    envelope = {
        "v": SCHEMA_VERSION,
        "type": type(payload).__name__,
        "session": session,
        "seq": seq,
        "body": asdict(payload),
    }
    return json.dumps(envelope, separators=(",", ":"))


@dataclass(frozen=True)
class Envelope:
    session: str
    seq: int
    body: Any


def trace_record(topic: str, text: str) -> dict[str, Any]:
    """One message as a trace keeps it: parsed if it is JSON, cut if it is not, only its size if too big.

    A trace never raises on what it hears and never repeats a huge payload.
    """
    record: dict[str, Any] = {"t": round(time.time(), 6), "topic": topic}
    if len(text) > MAX_BYTES:
        record["oversized"] = len(text)
        return record
    try:
        envelope = json.loads(text)
    except (ValueError, RecursionError):
        envelope = None
    if isinstance(envelope, dict):
        record["message"] = envelope
    else:
        record["malformed"] = text[:500]
    return record


def decode(text: str, expected: type) -> Envelope:
    """Parse and check one message; raise :class:`MessageError` saying what is wrong."""
    if len(text) > MAX_BYTES:
        raise MessageError(f"payload of {len(text)} bytes exceeds the {MAX_BYTES}-byte limit")
    try:
        envelope = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise MessageError(f"not JSON: {exc}") from None
    if not isinstance(envelope, dict):
        raise MessageError("not a pelea envelope (expected a JSON object)")
    if envelope.get("v") != SCHEMA_VERSION:
        raise MessageError(f"schema version {envelope.get('v')!r}, this node speaks {SCHEMA_VERSION}")
    if envelope.get("type") != expected.__name__:
        raise MessageError(f"type {envelope.get('type')!r} where {expected.__name__} was expected")
    session, seq = envelope.get("session"), envelope.get("seq")
    if not isinstance(session, str) or not isinstance(seq, int) or isinstance(seq, bool):
        raise MessageError("envelope needs a string 'session' and an integer 'seq'")
    return Envelope(session, seq, _build(expected, envelope.get("body"), "body"))


def from_dict(kind: type, value: Any, where: str = "body") -> Any:
    """A payload read back from JSON (a node's memory), checked like a message body."""
    return _build(kind, value, where)


def _build(kind: Any, value: Any, where: str) -> Any:
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(kind)
        if value is None and type(None) in options:
            return None
        (inner,) = [o for o in options if o is not type(None)]
        return _build(inner, value, where)
    if origin is list:
        if not isinstance(value, list):
            raise MessageError(f"{where}: expected a list")
        (inner,) = typing.get_args(kind)
        return [_build(inner, item, f"{where}[{i}]") for i, item in enumerate(value)]
    if is_dataclass(kind):
        return _build_dataclass(kind, value, where)
    return _scalar(kind, value, where)


def _scalar(kind: Any, value: Any, where: str) -> Any:
    if kind is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if kind is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if kind is str and isinstance(value, str):
        return value
    if kind is bool and isinstance(value, bool):
        return value
    raise MessageError(f"{where}: expected {getattr(kind, '__name__', kind)}, got {type(value).__name__}")


@functools.cache
def _shape(kind: type) -> tuple[tuple[str, Any, bool], ...]:
    """(field, type, required) of a payload class: resolved once, not for every message."""
    hints = typing.get_type_hints(kind)
    return tuple(
        (item.name, hints[item.name], item.default is MISSING and item.default_factory is MISSING)
        for item in fields(kind)
    )


def _build_dataclass(kind: type, value: Any, where: str) -> Any:
    if not isinstance(value, dict):
        raise MessageError(f"{where}: expected an object for {kind.__name__}")
    shape = _shape(kind)
    unknown = set(value).difference(name for name, _, _ in shape)
    if unknown:
        raise MessageError(f"{where}: unknown field(s) {', '.join(sorted(unknown))}")
    arguments = {}
    for name, hint, required in shape:
        if name in value:
            arguments[name] = _build(hint, value[name], f"{where}.{name}")
        elif required:
            raise MessageError(f"{where}: missing field '{name}'")
    try:
        return kind(**arguments)
    except TypeError as exc:
        raise MessageError(f"{where}: {exc}") from None


def snapshot_of(state: WorldState) -> StateSnapshot:
    return StateSnapshot(
        facts=[list(atom) for atom in sorted(state.facts)],
        values=[FluentValue(list(key), value) for key, value in sorted(state.values.items())],
    )


def state_of(snapshot: StateSnapshot) -> WorldState:
    facts: frozenset[GroundAtom] = frozenset(tuple(f) for f in snapshot.facts if f)
    return WorldState(facts, {tuple(v.fluent): v.value for v in snapshot.values if v.fluent})
