"""What a node must not forget when it is killed: one small journal file in the run folder.

A node stopped by SIGKILL gets no chance to save anything, so the nodes that
hold session state (monitoring's belief and authorizations, the simulated
robot's ground truth, decision support's answered requests) write it after
every change and before they announce it. A memory is a set of named entries;
each write appends one line to ``NODE.jsonl`` with only the entries that
changed — one ``write`` on a file kept open. A node whose memory grows with the
session (every action the robot performed, every plan decision support sent)
so writes what one action changed, not everything so far: writing the whole
memory at every action cost the robot milliseconds late in a long session, on
the way of every feedback. The first line of a journal holds the whole memory; a
restarted node folds the lines after it, passing over a last line a kill cut
short. When the journal grows past :data:`COMPACT_BYTES` (and twice the whole
memory) it is replaced, atomically, by one line holding the whole memory.
"""

from __future__ import annotations

import fcntl
import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from pelea_py.core.files import write_atomically
from pelea_py.errors import PeleaError

#: A journal larger than this (and than twice the whole memory) is compacted to one line.
COMPACT_BYTES = 1 << 20
#: The journal's lines: the whole memory, or the entries set and dropped since the line before.
WHOLE, SET, DROP = "whole", "set", "drop"


class NodeMemory:
    """``FOLDER/NODE.jsonl``; with no folder (a node started by hand) nothing is kept."""

    def __init__(self, folder: str | Path, node: str) -> None:
        self.path = Path(folder) / f"{node}.jsonl" if folder else None
        self._journal: int | None = None  # the open file, appended to
        self._lock: int | None = None
        self._size = 0
        self._entries: dict[str, str] = {}  # the memory as kept so far, each entry encoded
        self._whole_size = 0
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)  # once: keep() is on every action's path

    def claim(self) -> None:
        """This process is the node: a second live process of it (a restart before the old one
        ended) would write a journal the other replaces — refused, loudly, instead."""
        if self.path is None:
            return
        lock = os.open(self.path.with_suffix(".lock"), os.O_RDWR | os.O_CREAT, 0o600)
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(lock)
            raise MemoryInUse(f"{self.path}: another process of this node is still using its memory") from None
        self._lock = lock  # held until this process ends

    def close(self) -> None:
        """The journal and the claim let go (a node destroyed; a process that ends lets go anyway)."""
        for descriptor in (self._journal, self._lock):
            if descriptor is not None:
                os.close(descriptor)
        self._journal = self._lock = None

    def recall(self) -> dict[str, Any] | None:
        """What the previous run of this node kept, or None on a first start."""
        if self.path is None or not self.path.is_file():
            return None
        try:
            lines = self.path.read_bytes().splitlines()
        except OSError as error:
            raise UnreadableMemory(f"{self.path}: unreadable node memory: {error}") from None
        entries = _folded(self.path, lines)
        if entries is not None:
            self._entries = {name: _json(value) for name, value in entries.items()}
        return entries

    def keep(self, changes: Mapping[str, Any], drop: Iterable[str] = ()) -> None:
        """Set the entries in ``changes`` and remove those named in ``drop``: one line of just these.

        Each entry is encoded as it is kept, so a value the node changes afterwards is not
        changed in its memory too (and a compaction writes the text kept, not encodes it again).
        """
        if self.path is None:
            return
        encoded = {name: _json(value) for name, value in changes.items()}
        dropped = [name for name in drop if name in self._entries]
        self._entries.update(encoded)
        for name in dropped:
            del self._entries[name]
        line = _record(SET, encoded, dropped)
        if self._journal is None or self._size + len(line) > max(COMPACT_BYTES, 2 * self._whole_size):
            self._start_journal()
            return
        try:
            _write_all(self._journal, line)
        except OSError:  # a full disk, say: the line may be cut short, and lines after it would be unreadable
            os.close(self._journal)
            self._journal = None  # so the next keep writes the whole memory anew, this change included
            raise
        self._size += len(line)

    def _start_journal(self) -> None:
        """A journal holding the whole memory replaces the old one at once; changes are appended."""
        assert self.path is not None
        if self._journal is not None:
            os.close(self._journal)
            self._journal = None
        line = _record(WHOLE, self._entries, [])
        write_atomically(self.path, line)
        self._journal = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        self._size = self._whole_size = len(line)


def _json(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"))


def _record(kind: str, encoded: Mapping[str, str], dropped: list[str]) -> bytes:
    """One journal line from entries already encoded: ``{"whole": …}`` or ``{"set": …, "drop": […]}``."""
    body = ",".join(f"{_json(name)}:{text}" for name, text in encoded.items())
    tail = f',"{DROP}":{_json(dropped)}' if dropped else ""
    return f'{{"{kind}":{{{body}}}{tail}}}\n'.encode()


def _folded(path: Path, lines: list[bytes]) -> dict[str, Any] | None:
    """The last whole memory with the changes after it; a last line cut by a kill is passed over."""
    records: list[dict[str, Any]] = []
    for number, line in enumerate(lines, 1):
        try:
            record = json.loads(line)
        except ValueError:
            if not any(rest.strip() for rest in lines[number:]):
                break  # the last write, cut short by a kill: the memory as it was before it
            raise UnreadableMemory(f"{path}:{number}: node memory line is not JSON (the file was changed)") from None
        if not isinstance(record, dict) or not record or not ({WHOLE, SET, DROP} >= record.keys()):
            raise UnreadableMemory(f"{path}:{number}: not a node memory line")
        records.append(record)
    wholes = [index for index, record in enumerate(records) if WHOLE in record]
    if not wholes:
        if any(line.strip() for line in lines):
            raise UnreadableMemory(f"{path}: node memory holds no complete JSON object")
        return None
    entries = dict(records[wholes[-1]][WHOLE])
    for record in records[wholes[-1] + 1:]:
        entries.update(record.get(SET, {}))
        for name in record.get(DROP, []):
            entries.pop(name, None)
    return entries


def read_memory(folder: str | Path, node: str) -> dict[str, Any] | None:
    """What ``node`` last kept in the memory folder of a run (for tests and tools)."""
    return NodeMemory(folder, node).recall()


def _write_all(descriptor: int, data: bytes) -> None:
    view = memoryview(data)
    while view:  # one write, unless a signal cut it short
        view = view[os.write(descriptor, view):]


class UnreadableMemory(PeleaError):
    """A memory file that cannot be read back: the node says so instead of guessing a state."""


class MemoryInUse(PeleaError):
    """Another live process of the same node holds its memory."""
