"""SIGINT and SIGTERM to the launcher stop every node within 2 s, every time, with a complete trace.

Six repetitions run in ``make test``; the fifty of the robustness issue run in ``make soak``.
"""

from __future__ import annotations

import json
import signal
import time

import pytest

from tests.system import Session, alive


def _stop_once(folder, index: int) -> float:
    session = Session(folder, ["rehabilitation", "--timeout", "120", "--set", "sim_robot.delay_once=detect-patient=60"])
    try:
        session.wait_for(lambda: len(session.node_pids()) == 6, 60, "all six nodes")
        pids = session.node_pids()
        time.sleep(0.5 if index % 3 == 0 else 2.5)  # while the nodes boot, or once the session runs
        sig = signal.SIGINT if index % 2 == 0 else signal.SIGTERM
        started = time.monotonic()
        session.process.send_signal(sig)
        assert session.wait(timeout=15) == 130, session.output()
        stopped = time.monotonic() - started
        assert [name for name, pid in pids.items() if alive(pid)] == []
        for line in session.trace_path().read_text().splitlines():
            json.loads(line)  # every line complete and valid JSON
        return stopped
    finally:
        session.close()


@pytest.mark.parametrize("repetitions", [pytest.param(6, id="6"), pytest.param(50, marks=pytest.mark.soak, id="50")])
def test_signals_stop_every_node_within_two_seconds(tmp_path, repetitions):
    times = [_stop_once(tmp_path / f"run-{i}", i) for i in range(repetitions)]
    print(f"stop times over {repetitions} runs: max {max(times):.2f} s, median {sorted(times)[len(times) // 2]:.2f} s")
    assert max(times) < 2.0, times
