"""Every payload the nodes exchange: typed dataclasses, JSON in ``std_msgs/String``.

The PyPI ROS wheels cannot build custom interface packages, so payloads travel
as JSON. Keeping all of them here, with one strict decoder, means a node never
sees a malformed message: :func:`decode` raises :class:`MessageError` and the
node logs and drops it. Every envelope carries the schema version, the session
id, its sender and the sender's sequence number, and ends with the MAC of the
run's secret (:mod:`pelea_py.auth`); ``again`` marks a message sent once more
because its reader may have missed it (the same content under a new number).
"""

from __future__ import annotations

import functools
import json
import time
import types
import typing
from collections.abc import Callable, Iterable, Iterator
from dataclasses import MISSING, dataclass, field, fields, is_dataclass
from typing import Any

from pelea_py.auth import AuthError, ReplayGuard, seal, sender_id, unseal
from pelea_py.state import GroundAtom, WorldState

SCHEMA_VERSION = 2
#: Larger payloads are refused before parsing, in one short log line: the largest message of a
#: session (a state or plan of an IPC problem of size 12) is a few tens of kilobytes.
MAX_BYTES = 512 * 1024


class MessageError(ValueError):
    """A payload that is not JSON, not ours, of another version, or of the wrong shape."""


@dataclass(frozen=True)
class Step:
    """One ground action of a plan: ``greet-patient nao p1``. The one plan-step type of the project —
    planners, monitoring, messages — it unpacks as ``name, args = step``."""

    name: str
    args: list[str]

    def text(self) -> str:
        return f"({' '.join([self.name, *self.args])})"

    def __iter__(self) -> Iterator[Any]:
        return iter((self.name, self.args))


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


#: The plan, the status and the pending request are state, not events: a late or restarted reader
#: gets the latest one (DDS keeps it with its writer).
LATCHED_TOPICS = frozenset({"/pelea/plan", "/pelea/status", "/pelea/replan_request"})
#: Actions and their outcomes: the last few stay with their writer, so a restarted reader gets the
#: action in flight again (its dispatch id makes it done at most once) and a reader slowed down by a
#: flood still gets every one (with only the latest kept, a newer dispatch replaced one not yet read).
REDELIVERED_TOPICS = frozenset({"/pelea/action_dispatch", "/robot/command", "/pelea/action_result", "/robot/feedback"})
#: Topics whose writers hand a new reader what they kept (a restarted reader gets it again).
KEPT_TOPICS = LATCHED_TOPICS | REDELIVERED_TOPICS
#: A message on any other topic is news: one sent before its reader started is a replay.
REPLAY_GRACE = 2.0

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


def encode(payload: Any, session: str, seq: int, *, sender: str, topic: str, secret: bytes,
           again: bool = False) -> str:
    """One sealed envelope: only a holder of the run's secret can make one that a node takes."""
    envelope: dict[str, Any] = {
        "v": SCHEMA_VERSION,
        "type": type(payload).__name__,
        "session": session,
        "sender": sender,
        "seq": seq,
        "sent": round(time.time(), 3),
    }
    if again:
        envelope["again"] = True
    envelope["body"] = to_plain(payload)
    return seal(secret, topic, json.dumps(envelope, separators=(",", ":")))


@dataclass(frozen=True)
class Envelope:
    session: str
    sender: str
    seq: int
    body: Any
    again: bool = False
    sent: float = 0.0  # the sender's wall clock


def trace_record(topic: str, text: str, check: Callable[[str, str], Any] | None = None) -> dict[str, Any]:
    """One message as a trace keeps it: parsed if it is JSON, cut if it is not, only its size if too big.

    ``check`` (the reader's own decoder) judges it: what it refuses is kept with ``rejected`` and
    the reason, so nobody reading the trace takes a forged or replayed message for a real one.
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
    if check is not None:
        try:
            check(topic, text)
        except MessageError as error:
            record["rejected"] = str(error)[:300]
    return record


def is_real(record: dict[str, Any], session: str) -> bool:
    """A trace record of this session's own traffic: not rejected, of the session."""
    message = record.get("message")
    return isinstance(message, dict) and "rejected" not in record and message.get("session") == session


def told_once(records: Iterable[dict[str, Any]], session: str) -> Iterator[dict[str, Any]]:
    """The session's real records, each message once: a copy sent ``again`` whose topic and body were
    already told is left out (but kept when it is the only copy a reader got)."""
    told: set[str] = set()
    for record in records:
        if not is_real(record, session):
            continue
        message = record["message"]
        key = json.dumps([record.get("topic"), message.get("body")], sort_keys=True)
        if message.get("again") and key in told:
            continue
        told.add(key)
        yield record


def decode(text: str, expected: type, *, topic: str | None = None, secret: bytes | None = None,
           guard: ReplayGuard | None = None) -> Envelope:
    """Parse and check one message; raise :class:`MessageError` saying what is wrong.

    With ``secret`` the MAC is checked first (a stranger's message costs one hash, never a parse);
    with ``guard`` a number already taken from its sender on this topic is refused.
    """
    if len(text) > MAX_BYTES:
        raise MessageError(f"payload of {len(text)} bytes exceeds the {MAX_BYTES}-byte limit")
    if secret is not None:
        try:
            text = unseal(secret, topic or "", text)
        except AuthError as error:
            raise MessageError(str(error)) from None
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
    session, sender, seq = envelope.get("session"), envelope.get("sender"), envelope.get("seq")
    if not isinstance(session, str) or not isinstance(sender, str) or not isinstance(seq, int) or isinstance(seq, bool):
        raise MessageError("envelope needs a string 'session' and 'sender' and an integer 'seq'")
    sent = envelope.get("sent", 0.0)
    if not isinstance(sent, (int, float)) or isinstance(sent, bool):
        raise MessageError("envelope needs a number 'sent'")
    body = _build(expected, envelope.get("body"), "body")
    if guard is not None:
        try:
            guard.take(sender, topic or "", seq)
        except AuthError as error:
            raise MessageError(str(error)) from None
    return Envelope(session, sender, seq, body, envelope.get("again") is True, float(sent))


class SessionWire:
    """How one process speaks and listens in one session: it seals what it sends and checks what it hears.

    Every process of a run (nodes, the run's trace, ``pelea inject``/``status``/``echo``, the
    editor) has one; they share the session id and the secret, each is its own sender.
    """

    def __init__(self, session: str, secret: bytes, name: str) -> None:
        self.session = session
        self.secret = secret
        self.sender = sender_id(name)
        self.guard = ReplayGuard()
        self.started = time.time()
        self._seq = 0

    def encode(self, topic: str, payload: Any, again: bool = False) -> str:
        self._seq += 1
        return encode(payload, self.session, self._seq, sender=self.sender, topic=topic, secret=self.secret,
                      again=again)

    def decode(self, topic: str, text: str, expected: type | None = None) -> Envelope:
        """The message if it is this run's, sealed, new and well formed; else :class:`MessageError`."""
        envelope = decode(text, expected or TOPICS[topic], topic=topic, secret=self.secret, guard=self.guard)
        if envelope.session != self.session:
            raise MessageError(f"session '{envelope.session}' is not this run's '{self.session}'")
        if topic not in KEPT_TOPICS and envelope.sent < self.started - REPLAY_GRACE:
            raise MessageError(f"replayed: sent {self.started - envelope.sent:.1f} s before this reader started")
        return envelope

    def check(self, topic: str, text: str) -> None:
        """:meth:`decode` for a trace, which keeps every message and only marks what it refuses."""
        self.decode(topic, text)


def dispatch_id(plan_id: int, index: int) -> str:
    """The id of step ``index`` of plan ``plan_id``: deterministic, so a re-sent authorization never
    performs an action twice."""
    return f"{plan_id}:{index}"


def dispatch_parts(ident: str) -> tuple[int, int]:
    """(plan id, step index) of a dispatch id; :class:`MessageError` if it is not one."""
    plan, colon, index = ident.partition(":")
    if not (colon and plan.isdigit() and index.isdigit()):
        raise MessageError(f"'{ident}' is not a dispatch id (PLAN:STEP)")
    return int(plan), int(index)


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
    at once, not at every message (a 200-fact state took 2.3 ms to read field by field)."""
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
        return lambda value: {name: write(getattr(value, name)) for name, write in writers}
    return lambda value: value


def snapshot_of(state: WorldState) -> StateSnapshot:
    return StateSnapshot(
        facts=[list(atom) for atom in sorted(state.facts)],
        values=[FluentValue(list(key), value) for key, value in sorted(state.values.items())],
    )


def state_of(snapshot: StateSnapshot) -> WorldState:
    facts: frozenset[GroundAtom] = frozenset(tuple(f) for f in snapshot.facts if f)
    return WorldState(facts, {tuple(v.fluent): v.value for v in snapshot.values if v.fluent})
