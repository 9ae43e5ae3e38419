"""What a node must not forget when it is killed: one small journal file in the run folder.

A node stopped by SIGKILL gets no chance to save anything, so the nodes that
hold session state (monitoring's belief and authorizations, the simulated
robot's ground truth, decision support's answered requests) write it after
every change and before they announce it. Each write appends the whole memory
as one line to ``NODE.jsonl`` — one ``write`` on a file kept open, where a
temporary file renamed over the old one cost a file creation and a rename at
every action (0.3-1 ms, on the way of every message). A restarted node takes the
last complete line: the previous state or the new one, never half of one. When
the journal grows past :data:`COMPACT_BYTES` it is replaced, atomically, by its
last line.
"""

from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path
from typing import Any

#: A journal larger than this is compacted to its last line (a rename, once in a while).
COMPACT_BYTES = 1 << 20


class NodeMemory:
    """``FOLDER/NODE.jsonl``; with no folder (a node started by hand) nothing is kept."""

    def __init__(self, folder: str | Path, node: str) -> None:
        self.path = Path(folder) / f"{node}.jsonl" if folder else None
        self._journal: int | None = None  # the open file, appended to
        self._lock: int | None = None
        self._size = 0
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
        for line in reversed(lines):  # the last complete line: a kill may have cut the one after it
            try:
                data = json.loads(line)
            except ValueError:
                continue
            if isinstance(data, dict):
                return data
        if any(line.strip() for line in lines):
            raise UnreadableMemory(f"{self.path}: node memory holds no complete JSON object")
        return None

    def keep(self, data: dict[str, Any]) -> None:
        if self.path is None:
            return
        line = (json.dumps(data, separators=(",", ":")) + "\n").encode("utf-8")
        if self._journal is None or self._size + len(line) > COMPACT_BYTES:
            self._start_journal(line)
            return
        _write_all(self._journal, line)
        self._size += len(line)

    def _start_journal(self, line: bytes) -> None:
        """A journal holding ``line`` alone replaces the old one at once; later lines are appended."""
        assert self.path is not None
        if self._journal is not None:
            os.close(self._journal)
            self._journal = None
        write_atomically(self.path, line)
        self._journal = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        self._size = len(line)


def read_memory(folder: str | Path, node: str) -> dict[str, Any] | None:
    """What ``node`` last kept in the memory folder of a run (for tests and tools)."""
    return NodeMemory(folder, node).recall()


def _write_all(descriptor: int, data: bytes) -> None:
    view = memoryview(data)
    while view:  # one write, unless a signal cut it short
        view = view[os.write(descriptor, view):]


def write_atomically(path: Path, content: str | bytes) -> None:
    """Write ``content`` to ``path`` so that a reader (or a restart) sees the old file or the new one.

    A file that exists keeps its permissions; a failed write leaves no staging file behind.
    """
    staging = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        staging.write_bytes(content.encode("utf-8") if isinstance(content, str) else content)
        if path.exists():
            os.chmod(staging, path.stat().st_mode & 0o7777)
        os.replace(staging, path)
    except OSError:
        staging.unlink(missing_ok=True)
        raise


class UnreadableMemory(Exception):
    """A memory file that cannot be read back: the node says so instead of guessing a state."""


class MemoryInUse(Exception):
    """Another live process of the same node holds its memory."""
