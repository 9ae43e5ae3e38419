"""Long robustness runs, behind the ``soak`` marker (``make soak``).

* ``PELEA_SOAK_SESSIONS`` (default 200) short rehabilitation sessions, each with a
  seeded random "patient left", a failed command and a delayed command: every
  one must reach its goal (all are reachable) and leave no process behind.
* A ``PELEA_SOAK_MINUTES`` (default 10) session whose nodes' memory is sampled:
  after warm-up it must stay flat (reported in the test output).
"""

from __future__ import annotations

import os
import random
import time
from pathlib import Path

import pytest

from tests.system import Session, alive

pytestmark = pytest.mark.soak
ACTIONS = ["detect-patient", "identify-patient", "greet-patient", "go-to-training-area", "start-training",
           "execute-pose", "correct-pose", "finish-pose"]


def test_many_sessions_with_random_events_failures_and_delays_reach_their_goals(tmp_path):
    sessions = int(os.environ.get("PELEA_SOAK_SESSIONS", "200"))
    failures = []
    for index in range(sessions):
        rng = random.Random(index)
        args = ["rehabilitation", "--timeout", "120", "--set", "sim_robot.command_duration=0.02",
                "--set", f"sim_robot.fail_once={rng.choice(ACTIONS)}",
                "--set", f"sim_robot.delay_once={rng.choice(ACTIONS)}={rng.uniform(0.1, 1.0):.2f}",
                "--inject-after", rng.choice(ACTIONS), "patient-left p1"]
        session = Session(tmp_path / f"s{index}", args)
        try:
            session.wait_for(lambda s=session: s.node_pids(), 60, "the nodes to start")
            pids = session.node_pids()
            code = session.wait(timeout=150)
            leaked = [name for name, pid in pids.items() if alive(pid)]
            if code != 0 or leaked:
                failures.append((index, code, leaked, session.output()[-2000:]))
        finally:
            session.close()
    print(f"{sessions} sessions, {len(failures)} failed")
    assert not failures, failures[:3]


def _rss_kb(pid: int) -> int | None:
    try:
        lines = Path(f"/proc/{pid}/status").read_text().splitlines()
    except FileNotFoundError:
        return None  # the session just ended
    return next((int(line.split()[1]) for line in lines if line.startswith("VmRSS:")), None)


def test_memory_stays_flat_over_a_long_session(tmp_path):
    minutes = float(os.environ.get("PELEA_SOAK_MINUTES", "10"))
    model = tmp_path / "long.xml"
    source = Path(__file__).resolve().parents[1] / "scenarios" / "rehabilitation" / "model.xml"
    model.write_text(source.read_text().replace('args="e1" value="3"', 'args="e1" value="60"'))
    per_command = minutes * 60 / (186 * 1.7)  # 186 actions of 1.7 commands on average: the session lasts `minutes`
    session = Session(tmp_path / "long", [str(model), "--timeout", str(minutes * 60 + 300),
                                          "--set", f"sim_robot.command_duration={per_command:.3f}"])
    try:
        session.wait_for(lambda: len(session.node_pids()) == 6, 60, "the nodes")
        session.wait_for_dispatch("execute-pose", timeout=300)
        pids = session.node_pids()
        samples: dict[str, list[int]] = {name: [] for name in pids}
        deadline = time.monotonic() + minutes * 60
        while time.monotonic() < deadline and session.process.poll() is None:
            for name, pid in pids.items():
                rss = _rss_kb(pid)
                if rss is not None:
                    samples[name].append(rss)
            time.sleep(max(1.0, minutes * 60 / 40))
    finally:
        session.close()
    assert session.process.returncode in (None, 0), session.output()
    report = {name: (values[len(values) // 4], values[-1]) for name, values in samples.items() if values}
    for name, (warm, last) in report.items():
        print(f"{name:18} RSS after warm-up {warm / 1024:7.1f} MiB, at the end {last / 1024:7.1f} MiB")
    grown = {name: (warm, last) for name, (warm, last) in report.items() if last > warm * 1.2 + 20 * 1024}
    assert not grown, grown
