"""``kill -9`` of one node mid-session: the launcher restarts it, it re-synchronises, the goal is reached.

Each node is killed in its own session while an action is in flight. What the
user cares about is checked on the robot itself (its memory records what it
really performed): no completed action is performed twice, and what it performed
takes the true world to the goals.
"""

from __future__ import annotations

import json
import os
import signal

import pytest
import yaml

from pelea_py.app.topology import STANDARD
from pelea_py.core.codec import from_dict
from pelea_py.core.payloads import StateSnapshot, Step, state_of
from pelea_py.core.pddl_input import load_task
from pelea_py.core.robot_protocol import performed_in
from pelea_py.ros.memory import read_memory
from tests.system import Session, alive


@pytest.fixture()
def session(tmp_path):
    started: list[Session] = []

    def start(*args: str) -> Session:
        started.append(Session(tmp_path, list(args)))
        return started[-1]

    yield start
    for each in started:
        each.close()


def _robot_memory(session: Session) -> dict:
    return read_memory(session.trace_path().parent / "memory", "sim_robot")


def _kill_when_dispatched(session: Session, node: str, count: int) -> int:
    session.wait_for(lambda: len(session.dispatched()) >= count, 90, f"{count} dispatches")
    pid = session.node_pids()[node]
    os.kill(pid, signal.SIGKILL)
    return pid


def _restarts(session: Session) -> list[dict]:
    return [r["restart"] for r in session.records() if r["topic"] == "launcher" and "restart" in r]


#: How each node is caught: what the session is given, and at which dispatch the node dies.
#: Monitoring and lowToHigh die just before the action's outcome comes, which then reaches them
#: only by re-delivery; execution and highToLow come back while the (slow) action still runs, so
#: they send it again; the robot dies in the middle of it; decision support is needed again later.
CASES = {
    "sim_robot": ([], 6),
    "low_to_high": ([], 6),
    "high_to_low": (["--set", "sim_robot.delay_once=execute-pose=5"], 6),
    "execution": (["--set", "sim_robot.delay_once=execute-pose=5"], 6),
    "decision_support": (["--set", "sim_robot.fail_once=correct-pose"], 3),
    "monitoring": ([], 6),
}


@pytest.mark.parametrize("node", STANDARD.names())
def test_a_killed_node_is_restarted_and_the_session_reaches_its_goal_without_repeating_an_action(session, node):
    extra, kill_at = CASES[node]
    run = session("rehabilitation", "--timeout", "150", "--set", "sim_robot.command_duration=0.15", *extra)
    killed = _kill_when_dispatched(run, node, kill_at)

    assert run.wait(timeout=150) == 0, run.output()
    (restart,) = _restarts(run)
    assert (restart["node"], restart["code"], restart["count"]) == (node, -signal.SIGKILL, 1)
    assert restart["pid"] != killed and not alive(killed) and not alive(restart["pid"])
    assert f"NODE {node} killed by signal 9: restarted (1)" in run.output()
    assert run.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"

    outcomes: dict[str, set[str]] = {}
    for feedback in run.bodies("/robot/feedback"):
        outcomes.setdefault(feedback["dispatch_id"], set()).add(feedback["status"])
    assert all(len(statuses) == 1 for statuses in outcomes.values()), f"a command was run again: {outcomes}"
    robot = _robot_memory(run)
    performed_ids = [ident for ident, _ in performed_in(robot)]
    performed = [step for _, step in performed_in(robot)]
    assert len(performed_ids) == len(set(performed_ids)), f"an action was performed twice: {performed_ids}"
    plans = {p["plan_id"]: p for p in run.plans()}
    if node == "decision_support":
        failed = [r for r in run.bodies("/pelea/action_result") if r["status"] == "failed"]
        assert [r["step"]["name"] for r in failed] == ["correct-pose"]
        # The second plan is the restarted node's, and it is the one the session finished on. (Read from the
        # status: once, the trace missed that plan — the observer had not yet matched the new node's writer.)
        assert run.bodies("/pelea/status")[-1]["plan_id"] == 2 and set(plans) <= {1, 2}
        restarted_part = _log(run, "decision_support").split("ready:")[2]  # the second start's log
        assert "plan 2: solved" in restarted_part
    else:
        (plan,) = plans.values()
        assert performed == [Step(**s) for s in plan["steps"]], "the robot did not perform the plan exactly once"
    assert _true_world_reaches_goals(run, robot)
    # Every node remembers which messages it took from whom, so a replay to the restarted one is refused.
    kept = read_memory(run.trace_path().parent / "memory", node)
    assert kept is not None and kept["replay_guard"], f"{node} kept no replay guard"


def _log(session: Session, node: str) -> str:
    return (session.trace_path().parent / "logs" / f"{node}.log").read_text()


def _true_world_reaches_goals(session: Session, robot: dict) -> bool:
    params = yaml.safe_load((session.trace_path().parent / "params.yaml").read_text())["/**"]["ros__parameters"]
    task = load_task(params["domain"], params["problem"])
    return task.goals_hold(state_of(from_dict(StateSnapshot, robot["world"])))


def test_a_node_that_keeps_dying_ends_the_run_once_its_restarts_are_used_up(session):
    run = session("rehabilitation", "--timeout", "150", "--max-restarts", "0",
                  "--set", "sim_robot.command_duration=0.15")
    _kill_when_dispatched(run, "high_to_low", 2)
    assert run.wait(timeout=60) == 4
    assert "FAILED: node high_to_low killed by signal 9, and was restarted 0 time(s) already (--max-restarts 0)" \
        in run.output()
    assert not [name for name, pid in run.node_pids().items() if alive(pid)]
