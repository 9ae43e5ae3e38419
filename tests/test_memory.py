"""A node's memory: the last thing kept comes back after a kill, even one in the middle of a write."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pelea_py.ros import memory
from pelea_py.ros.memory import MemoryInUse, NodeMemory, UnreadableMemory, read_memory

ROOT = Path(__file__).resolve().parent.parent


def test_the_last_kept_memory_comes_back(tmp_path):
    kept = NodeMemory(tmp_path, "robot")
    for step in range(5):
        kept.keep({"step": step, "world": ["at p1 gym"] * step})
    assert read_memory(tmp_path, "robot") == {"step": 4, "world": ["at p1 gym"] * 4}
    assert read_memory(tmp_path, "monitoring") is None  # never kept: a first start


def test_a_line_cut_by_a_kill_is_passed_over_for_the_one_before(tmp_path):
    NodeMemory(tmp_path, "robot").keep({"step": 1})
    with open(tmp_path / "robot.jsonl", "ab") as journal:
        journal.write(b'{"step": 2, "wor')  # the kill came in the middle of this write
    assert read_memory(tmp_path, "robot") == {"step": 1}


def test_a_memory_with_nothing_complete_is_refused_not_guessed(tmp_path):
    (tmp_path / "robot.jsonl").write_text('{"step": ')
    with pytest.raises(UnreadableMemory, match="robot.jsonl: node memory holds no complete JSON object"):
        read_memory(tmp_path, "robot")


def test_a_restarted_node_starts_a_journal_of_its_own_and_a_long_one_is_compacted(tmp_path, monkeypatch):
    first = NodeMemory(tmp_path, "robot")
    first.keep({"run": 1})
    again = NodeMemory(tmp_path, "robot")  # restarted: it reads, then replaces the journal as it keeps
    assert again.recall() == {"run": 1}
    again.keep({"run": 2})
    assert (tmp_path / "robot.jsonl").read_text().splitlines() == ['{"whole":{"run":2}}']
    monkeypatch.setattr(memory, "COMPACT_BYTES", 200)
    for step in range(50):
        again.keep({"run": 2, "step": step})
    assert (tmp_path / "robot.jsonl").stat().st_size <= 200
    assert read_memory(tmp_path, "robot") == {"run": 2, "step": 49}


def test_each_line_holds_only_what_changed_and_a_restart_folds_them(tmp_path):
    kept = NodeMemory(tmp_path, "decision_support")
    plan = {"steps": ["greet-patient nao p1"] * 40}
    for number in range(1, 21):
        kept.keep({f"answered {number}": plan, "last": number}, drop=[f"answered {number - 16}"])
    lines = (tmp_path / "decision_support.jsonl").read_bytes().splitlines()
    assert len(lines) == 20 and len(lines[-1]) < 2 * len(lines[0])  # a line does not grow with the memory
    found = read_memory(tmp_path, "decision_support")
    assert found == {"last": 20, **{f"answered {n}": plan for n in range(5, 21)}}
    again = NodeMemory(tmp_path, "decision_support")  # restarted: its first line is the whole memory
    again.recall()
    again.keep({"last": 21}, drop=["answered 5"])
    assert read_memory(tmp_path, "decision_support") == {"last": 21, **{f"answered {n}": plan for n in range(6, 21)}}
    assert len((tmp_path / "decision_support.jsonl").read_bytes().splitlines()) == 1


def test_a_broken_line_before_the_last_is_refused_not_passed_over(tmp_path):
    kept = NodeMemory(tmp_path, "robot")
    kept.keep({"step": 1})
    kept.keep({"step": 2})
    lines = (tmp_path / "robot.jsonl").read_bytes().splitlines()
    (tmp_path / "robot.jsonl").write_bytes(lines[0] + b"\n" + b'{"set": {"st' + b"\n" + lines[1] + b"\n")
    with pytest.raises(UnreadableMemory, match=r"robot.jsonl:2: node memory line is not JSON"):
        read_memory(tmp_path, "robot")


def test_a_write_that_fails_midway_is_mended_by_the_next_keep(tmp_path, monkeypatch):
    kept = NodeMemory(tmp_path, "robot")
    kept.keep({"step": 1})

    def cut_short(descriptor, data):  # a full disk: part of the line written, then an error
        os.write(descriptor, data[:7])
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(memory, "_write_all", cut_short)
    with pytest.raises(OSError):
        kept.keep({"step": 2, "done 00000002": "x"})
    monkeypatch.undo()
    kept.keep({"step": 3})
    kept.keep({"world": "w"})
    assert read_memory(tmp_path, "robot") == {"step": 3, "done 00000002": "x", "world": "w"}


KEEPER = """
import sys
from pelea_py.ros.memory import NodeMemory
memory = NodeMemory(sys.argv[1], "robot")
step = 0
while True:
    step += 1
    memory.keep({"step": step, "performed": ["execute-pose nao p1 e1"] * (step % 300)})
    if step == 50:
        print("keeping", flush=True)
"""


def test_a_node_killed_while_it_keeps_its_memory_finds_a_whole_one(tmp_path):
    process = subprocess.Popen([sys.executable, "-c", KEEPER, str(tmp_path)], stdout=subprocess.PIPE,
                               env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert process.stdout.readline() == b"keeping\n"
    process.kill()
    process.wait(30)
    found = read_memory(tmp_path, "robot")
    assert found is not None and found["step"] >= 50
    assert found["performed"] == ["execute-pose nao p1 e1"] * (found["step"] % 300)


def test_a_second_live_process_of_the_same_node_is_refused(tmp_path):
    NodeMemory(tmp_path, "robot").claim()  # this one is the node (its lock is held by this test process)
    with pytest.raises(MemoryInUse, match="another process of this node is still using its memory"):
        NodeMemory(tmp_path, "robot").claim()
    NodeMemory(tmp_path, "monitoring").claim()  # another node: its own memory
