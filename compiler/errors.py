"""One error type for every problem found in a model, always with file and line.

A domain expert fixes a model from the message alone, so every message names
where the mistake is and what to do about it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass

from pelea_py.errors import PeleaError


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` (did you mean 'greeted'?)`` for a name close to one the model (or catalogue) has, else
    nothing: a typo is the likeliest reason a name is unknown."""
    close = difflib.get_close_matches(name, [k for k in known if k != name], n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


@dataclass(frozen=True)
class SourceRef:
    """Where an element of the model was written."""

    file: str
    line: int


class ModelError(PeleaError):
    """A model that cannot be compiled: malformed, invalid or inconsistent."""

    def __init__(self, where: SourceRef, message: str) -> None:
        super().__init__(f"{where.file}:{where.line}: {message}")
        self.where = where
        self.message = message

    def __str__(self) -> str:
        return f"{self.where.file}:{self.where.line}: {self.message}"


@dataclass(frozen=True)
class ModelWarning:
    """Something the model may not mean: compiled all the same, shown to the expert.

    Errors are for what a model cannot mean; a warning is for what it might mean
    (a variable used once may be a typo, or a deliberate free choice).
    """

    where: SourceRef
    message: str

    def __str__(self) -> str:
        return f"{self.where.file}:{self.where.line}: warning: {self.message}"
