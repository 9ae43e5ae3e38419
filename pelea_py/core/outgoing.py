"""What a decisions class answers with: the messages to publish, in order."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Outgoing:
    """One message to publish on ``topic``; ``again``: the same once more, for a reader that may have missed it.

    ``payload`` may be a function that makes it: made when sent, after the messages before it,
    so that introspection (the predicted state) never holds up an authorization.
    """

    topic: str
    payload: Any
    again: bool = False

    def body(self) -> Any:
        """The payload (made now if it is a function; None: nothing to send)."""
        return self.payload() if callable(self.payload) else self.payload
