"""Writing a compilation's files so that a failure leaves nothing half-written.

Everything is first written into a fresh temporary folder beside the target;
only when every file is complete is it moved into place. Catalogues the
engineer has edited are never overwritten; a skeleton nobody touched is written
anew, for the model as it is now.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from compiler.catalogue_skeleton import unedited

#: Files the user is expected to edit after the first compilation.
EDITABLE = frozenset({"high_to_low.yaml", "low_to_high.yaml"})


def is_edited(path: Path) -> bool:
    """Whether ``path`` is a catalogue someone wrote or edited (kept), not an untouched skeleton."""
    try:
        return not unedited(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return False
    except (OSError, UnicodeDecodeError):
        return True  # unreadable as ours: someone's file, left alone


def write_outputs(outdir: Path, files: dict[str, str]) -> list[str]:
    """Write ``files`` into ``outdir``; return the names actually written.

    A new folder appears whole; an existing one is swapped for the new one in two
    renames (your edited catalogues carried over), so a reader never sees half of
    each. The staging folder is made on the output's own file system — inside the
    output when that is a mount point of its own — and one left by a killed run is
    removed the next time.
    """
    outdir = outdir.resolve()
    outdir.parent.mkdir(parents=True, exist_ok=True)
    _remove_leftovers(outdir)
    if outdir.is_dir() and os.path.ismount(outdir):
        return _write_in_place(outdir, files)
    staging = Path(tempfile.mkdtemp(prefix=f".{outdir.name}-staging-", dir=outdir.parent))
    os.chmod(staging, outdir.stat().st_mode & 0o7777 if outdir.is_dir() else 0o777 & ~_umask())  # not mkdtemp's 0700
    try:
        kept = [n for n in files if n in EDITABLE and is_edited(outdir / n)]
        for name, text in files.items():
            if name not in kept:
                (staging / name).write_text(text, encoding="utf-8")
        if not outdir.exists():
            os.replace(staging, outdir)
            return sorted(files)
        for name in os.listdir(outdir):  # what the folder had besides (and the kept catalogues) stays
            if not (staging / name).exists():
                os.replace(outdir / name, staging / name)
        old = outdir.with_name(f".{outdir.name}-staging-old")
        os.replace(outdir, old)
        os.replace(staging, outdir)
        shutil.rmtree(old, ignore_errors=True)
        return sorted(n for n in files if n not in kept)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _write_in_place(outdir: Path, files: dict[str, str]) -> list[str]:
    """A mount point cannot be renamed: each file is replaced atomically from inside it."""
    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=outdir))
    try:
        written = []
        for name, text in files.items():
            if name in EDITABLE and is_edited(outdir / name):
                continue
            (staging / name).write_text(text, encoding="utf-8")
            os.replace(staging / name, outdir / name)
            written.append(name)
        return sorted(written)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _umask() -> int:
    """The process's umask, read without setting it (os.umask would change it for every thread)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return 0o022


def _remove_leftovers(outdir: Path) -> None:
    for leftover in outdir.parent.glob(f".{outdir.name}-staging-*"):
        shutil.rmtree(leftover, ignore_errors=True)
