"""A node that is alive and discovered but has stopped hearing: said within seconds, restarted, the goal reached.

The node is really stopped (SIGSTOP) while an action of the session is in flight,
so that it misses what comes next — the result, the authorization of the next step,
that step's dispatch — exactly as a node whose transport broke would. The session
must name the node and the topic in one line, restart it and go on, never wait in
silence until its time-out.
"""

from __future__ import annotations

import os
import re
import signal

import pytest

from pelea_py.core.robot_protocol import performed_in
from pelea_py.ros.memory import read_memory
from tests.system import Session, session_to_its_goal

#: The node stopped at the dispatch of greet-patient (a slow one), and what it then fails to act on.
CASES = {
    "monitoring": r"monitoring has not acted on the result of step 1:2 \(on /pelea/action_result\)",
    "execution": r"execution has not acted on the authorization of step 1:3 \(on /pelea/status\)",
    "high_to_low": r"high_to_low has not acted on dispatch 1:\d+ \(on /pelea/action_dispatch\)",
}


@pytest.mark.parametrize("node", list(CASES))
def test_a_node_that_stops_hearing_is_named_restarted_and_the_session_goes_on(tmp_path, node):
    run = Session(tmp_path, ["rehabilitation", "--timeout", "150", "--set", "sim_robot.command_duration=0.1",
                             "--set", "sim_robot.delay_once=greet-patient=2"])
    try:
        run.wait_for_dispatch("greet-patient", timeout=90)
        os.kill(run.node_pids()[node], signal.SIGSTOP)  # alive, discovered, and deaf
        assert run.wait(150) == 0, run.output()
    finally:
        run.close()
    said = run.output()
    stall = re.search(rf"STALL: {CASES[node]} for ([\d.]+) s: restarting {node}", said)
    assert stall, said
    assert float(stall.group(1)) < 30  # within seconds, not the session's time-out
    assert f"NODE {node}" in said and "restarted (1)" in said, said
    stalls = [r["stall"] for r in run.records() if r["topic"] == "launcher" and "stall" in r]
    assert [s["node"] for s in stalls] == [node], stalls
    robot = read_memory(run.trace_path().parent / "memory", "sim_robot")
    performed = [ident for ident, _ in performed_in(robot)]
    assert len(performed) == len(set(performed)), f"an action was performed twice: {performed}"


def test_a_session_without_trouble_says_nothing_of_stalls(tmp_path):
    run = session_to_its_goal(tmp_path, ["rehabilitation", "--set", "sim_robot.command_duration=0.05",
                                         "--inject-after", "correct-pose", "patient-left p1"])
    assert "STALL" not in run.output()
