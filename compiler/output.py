"""Writing a compilation's files so that a failure leaves nothing half-written.

Everything is first written into a fresh temporary folder beside the target;
only when every file is complete is it moved into place. Catalogues the
engineer may already have edited are never overwritten.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

#: Files the user is expected to edit after the first compilation.
EDITABLE = frozenset({"high_to_low.yaml", "low_to_high.yaml"})


def write_outputs(outdir: Path, files: dict[str, str]) -> list[str]:
    """Write ``files`` into ``outdir``; return the names actually written."""
    outdir = outdir.resolve()
    outdir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{outdir.name}-", dir=outdir.parent))
    try:
        for name, text in files.items():
            (staging / name).write_text(text, encoding="utf-8")
        if not outdir.exists():
            os.replace(staging, outdir)
            return sorted(files)
        written = []
        for name in files:
            if name in EDITABLE and (outdir / name).exists():
                continue
            os.replace(staging / name, outdir / name)
            written.append(name)
        return sorted(written)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
