"""What a node must not forget when it is killed: one small JSON file in the run folder.

A node stopped by SIGKILL gets no chance to save anything, so the nodes that
hold session state (monitoring's belief and authorizations, the simulated
robot's ground truth, decision support's answered requests) write it after
every change and before they announce it. The write is a temporary file renamed
over the old one, so a restarted node reads the previous state or the new one,
never half of one.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any


class NodeMemory:
    """``FOLDER/NODE.json``; with no folder (a node started by hand) nothing is kept."""

    def __init__(self, folder: str, node: str) -> None:
        self.path = Path(folder) / f"{node}.json" if folder else None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)  # once: keep() is on every action's path

    def recall(self) -> dict[str, Any] | None:
        """What the previous run of this node kept, or None on a first start."""
        if self.path is None or not self.path.is_file():
            return None
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as error:
            raise UnreadableMemory(f"{self.path}: unreadable node memory: {error}") from None
        if not isinstance(data, dict):
            raise UnreadableMemory(f"{self.path}: node memory is not a JSON object")
        return data

    def keep(self, data: dict[str, Any]) -> None:
        if self.path is not None:
            write_atomically(self.path, json.dumps(data, separators=(",", ":")))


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
