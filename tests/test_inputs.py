"""Inputs that are no files and outputs that must appear whole: one line each, nothing half-written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.output import _umask, write_outputs
from pelea_py.app.launcher import new_run_dir


def _pelea(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


@pytest.mark.parametrize("command", ["check", "compile"])
def test_a_device_or_a_fifo_is_no_model(tmp_path, command):
    fifo = tmp_path / "model.xml"
    os.mkfifo(fifo)
    for model in ("/dev/zero", str(fifo)):
        args = [command, model] + (["-o", str(tmp_path / "out")] if command == "compile" else [])
        done = _pelea(*args)
        assert done.returncode == 2 and done.stderr == f"{model}:1: not a regular file; give the model as a file\n"
    assert not (tmp_path / "out").exists()


def test_a_device_is_no_pddl_file(tmp_path):
    (tmp_path / "p.pddl").write_text("(define (problem p) (:domain d))")
    done = _pelea("run", "--domain", "/dev/zero", "--problem", str(tmp_path / "p.pddl"), "--runs-dir", str(tmp_path))
    assert done.returncode == 2 and done.stderr.strip() == "/dev/zero: not a regular file; give the PDDL domain as a file"


def test_an_empty_output_name_writes_nothing_here(tmp_path):
    done = _pelea("compile", "rehabilitation", "-o", "", cwd=tmp_path)
    assert done.returncode == 2 and "-o needs a folder name" in done.stderr and list(tmp_path.iterdir()) == []


def test_a_long_use_case_name_still_makes_a_run_folder(tmp_path):
    run_dir = new_run_dir(tmp_path, "a" * 250)
    assert run_dir.is_dir() and len(run_dir.name) < 100


def test_an_existing_output_folder_is_replaced_whole(tmp_path):
    out = tmp_path / "out"
    write_outputs(out, {"domain.pddl": "old", "high_to_low.yaml": "generated"})
    (out / "high_to_low.yaml").write_text("edited by hand")
    (out / "notes.txt").write_text("mine")
    (tmp_path / ".out-staging-left-by-a-kill").mkdir()
    written = write_outputs(out, {"domain.pddl": "new", "problem.pddl": "p", "high_to_low.yaml": "generated"})
    assert written == ["domain.pddl", "problem.pddl"]
    assert {p.name: p.read_text() for p in out.iterdir()} == {
        "domain.pddl": "new", "problem.pddl": "p", "high_to_low.yaml": "edited by hand", "notes.txt": "mine"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    assert out.stat().st_mode & 0o777 == 0o777 & ~_umask()  # the usual permissions, not a temp folder's 0700
