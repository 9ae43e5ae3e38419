"""The one base of every error pelea says to its user.

Each room raises its own kind (a model slip, a catalogue line, a message refused,
a run that cannot start), each derived from :class:`PeleaError`, so that the CLI,
the editor and a test can tell "pelea refused this, with a reason" from a bug
with one ``except``. Kinds that were value errors before stay value errors too.
"""

from __future__ import annotations


class PeleaError(Exception):
    """Something pelea refuses, with a message meant for the person who gave it."""


def describe_error(error: BaseException) -> str:
    """An exception in one line: its message, or its kind when it has none (``NotImplementedError``)."""
    return " ".join(str(error).split())[:200] or type(error).__name__
