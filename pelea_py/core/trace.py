"""A run's trace: every message heard, one JSON record a line, and how to read it back.

The observer writes it (:mod:`pelea_py.app.observer`), the editor's live view
and replay and the report read it (:mod:`pelea_py.report.story`). A record never
repeats a huge payload and marks what the session's nodes would refuse
(``rejected``), so nobody reading a trace takes a forged or replayed message for
one of the session's.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from pelea_py.core.codec import MAX_BYTES, MessageError


def trace_record(topic: str, text: str, check: Callable[[str, str], Any] | None = None) -> dict[str, Any]:
    """One message as a trace keeps it: the session's own parsed, any other only by size and digest.

    ``check`` (the reader's own decoder) judges it: what it refuses is kept with ``rejected`` and
    the reason — or ``other_run`` and the session, for a whole message of another run on the same
    domain (the check raises a :class:`MessageError` with a ``session``) — so nobody reading the
    trace takes a forged or replayed message for a real one, and a flood of refused messages costs
    the trace a short line each, never their text. A trace never raises on what it hears.
    """
    record: dict[str, Any] = {"t": round(time.time(), 6), "topic": topic}
    if len(text) > MAX_BYTES:
        record["oversized"] = len(text)
        return record
    refusal = None
    if check is not None:
        try:
            check(topic, text)
        except MessageError as error:
            refusal = error
    if refusal is None:
        try:
            envelope = json.loads(text)
        except (ValueError, RecursionError):
            envelope = None
        if isinstance(envelope, dict):
            record["message"] = envelope
            return record
        refusal = MessageError("not a JSON object")
    other = getattr(refusal, "session", None)
    if isinstance(other, str):
        record["other_run"] = other
    else:
        record["rejected"] = str(refusal)[:300]
    record["size"] = len(text)
    record["digest"] = hashlib.sha256(text.encode("utf-8", "surrogateescape")).hexdigest()[:16]
    return record


def refused(record: dict[str, Any]) -> bool:
    """A record of a message the session's processes refused (rejected, oversized, another run's)."""
    return "rejected" in record or "oversized" in record or "other_run" in record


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


def exit_cause(code: int) -> str:
    """How a process ended, as a person says it: ``killed by signal 9`` or ``exited with code 2``."""
    return f"killed by signal {-code}" if code < 0 else f"exited with code {code}"
