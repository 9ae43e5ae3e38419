"""The sealed envelope every message travels in, and the wire of one process in one session.

The PyPI ROS wheels carry no interface package of ours, so payloads travel as
JSON in ``std_msgs/String``. Every envelope carries the schema version, the
session id, its sender and the sender's sequence number, and ends with the MAC
of the run's secret (:mod:`pelea_py.ros.seal`); ``again`` marks a message sent
once more because its reader may have missed it (the same content under a new
number). :func:`decode` raises :class:`~pelea_py.core.codec.MessageError` on
anything else, so a node logs and drops it and never sees a malformed message.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass
from typing import Any

from pelea_py.core.codec import MAX_BYTES, MessageError, from_dict, to_plain
from pelea_py.core.topics import KEPT_TOPICS, TOPICS
from pelea_py.ros.seal import AuthError, ReplayGuard, seal, sender_id, strip_mac, unseal

SCHEMA_VERSION = 2
#: A message on a topic whose writers keep nothing is news: one sent before its reader started is a replay.
REPLAY_GRACE = 2.0
#: A sender on the wire: a node's name and a random id (:func:`pelea_py.ros.seal.sender_id`).
_SENDER = re.compile(r"[A-Za-z_]\w{0,99}\.[0-9a-f]{8}")


class OtherRun(MessageError):
    """A whole message of another run on the same ROS domain: refused here, but no forgery of this one."""

    def __init__(self, session: str) -> None:
        super().__init__(f"a message of another run (session '{session[:100]}')")
        self.session = session[:100]


def another_run(topic: str, text: str, session: str) -> str | None:
    """The session a refused message belongs to, when it is whole as another run's messages are: sealed
    (a MAC of the right form, with a secret that is not this run's), of the topic's type, from a sender
    named as senders are, naming a session that is not this one. Anything less is no run's message."""
    envelope_text = strip_mac(text) if len(text) <= MAX_BYTES and topic in TOPICS else None
    if envelope_text is None:
        return None
    try:
        envelope = decode(envelope_text, TOPICS[topic])
    except MessageError:
        return None
    if envelope.session == session or not _SENDER.fullmatch(envelope.sender):
        return None
    return envelope.session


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
    body = from_dict(expected, envelope.get("body"))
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
        """:meth:`decode` for a trace, which keeps every message and only marks what it refuses: a
        whole message of another run is refused as :class:`OtherRun`, told apart from forgeries."""
        try:
            self.decode(topic, text)
        except MessageError as error:
            other = another_run(topic, text, self.session)
            if other is not None:
                raise OtherRun(other) from None
            raise error


