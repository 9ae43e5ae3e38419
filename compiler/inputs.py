"""Reading an input file the way every command does: a regular file of bounded size, or one line why not.

A model or PDDL file named by mistake as ``/dev/zero`` would be read until memory
runs out, and a FIFO would block forever; neither is opened.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from pelea_py.errors import PeleaError

MAX_INPUT = 16 * 1024 * 1024  # bytes: a model of 10 000 states is about 2 MB


class InputError(PeleaError, ValueError):
    """A file that cannot be an input: the message names it and says why."""


def read_regular(path: str | Path, what: str = "file", limit: int = MAX_INPUT) -> bytes:
    try:
        info = os.stat(path)
    except OSError as error:
        raise InputError(f"{path}: cannot read the {what}: {error.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{path}: not a regular file; give the {what} as a file")
    if info.st_size > limit:
        raise InputError(f"{path}: the {what} is larger than {limit // (1024 * 1024)} MB")
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        raise InputError(f"{path}: cannot read the {what}: {error.strerror}") from None
    if len(data) > limit:
        raise InputError(f"{path}: the {what} is larger than {limit // (1024 * 1024)} MB")
    return data
