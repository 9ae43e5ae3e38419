"""Writing a file so that a reader sees the old one or the new one, never half of either.

Run files (``current-run.json``), a node's compacted memory, a saved model, a
report: each is replaced whole, so a process killed mid-write or a reader racing
the writer never finds a file cut short.
"""

from __future__ import annotations

import os
from pathlib import Path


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
