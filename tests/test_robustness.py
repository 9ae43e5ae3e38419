"""Nobody else steers the robot: garbage, forged, replayed and flooded messages on every topic.

Each attack runs against a real session (six node processes, the run's trace) from
another process on the same private domain (``tests/intruder.py``). What must hold
every time: the goal is reached by the real plan, every action performed by the robot
once and in the plan's order, nothing forged performed, and what was refused is in the
trace as refused, never as the session's.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from pelea_py.core.robot_protocol import performed_in
from pelea_py.core.topics import TOPICS
from pelea_py.ros.memory import read_memory
from tests.intruder import FORGERIES
from tests.system import Session


def _session(tmp_path, *extra: str, duration: float = 0.4) -> Session:
    return Session(tmp_path, ["rehabilitation", "--timeout", "240", "--set", f"sim_robot.command_duration={duration}",
                              *extra])


@pytest.fixture()
def session(tmp_path):
    started = _session(tmp_path)
    yield started
    started.close()


def intrude(session: Session, mode: str, seconds: float) -> str:
    attack = subprocess.run([sys.executable, "-m", "tests.intruder", str(session.runs), mode, str(seconds)],
                            env=session.env, capture_output=True, text=True, timeout=180)
    assert attack.returncode == 0, attack.stderr
    return attack.stdout


def performed(session: Session) -> list[tuple[str, str]]:
    """What the robot really did: (dispatch id, step) from its own memory."""
    memory = read_memory(session.trace_path().parent / "memory", "sim_robot")
    return [(ident, " ".join([step.name, *step.args])) for ident, step in performed_in(memory)]


def assert_the_real_plan_was_done_once(session: Session) -> None:
    """Goal reached; the robot did each step of the session's plans once, in their order, nothing else."""
    assert session.wait() == 0, session.output()
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"
    done = performed(session)
    assert len({ident for ident, _ in done}) == len(done), done  # no dispatch performed twice
    plans: dict[int, list] = {}
    for plan in session.plans():  # the first plan of an id is the one every node keeps
        plans.setdefault(plan["plan_id"], plan["steps"])
    for ident, step in done:
        plan, index = map(int, ident.split(":"))
        real = plans[plan][index]
        assert step == " ".join([real["name"], *real["args"]]), (ident, step)
    dispatched = [d["dispatch_id"] for d in session.bodies("/pelea/action_dispatch")]
    assert [ident for ident, _ in done] == [i for i in dispatched if i in dict(done)]  # in order, as the trace says
    assert not any("say" in step for _, step in done)


def node_logs(session: Session) -> dict[str, str]:
    return {p.stem: p.read_text(errors="replace") for p in session.trace_path().parent.glob("logs/*.log")}


def test_garbage_on_every_topic_is_dropped_and_the_session_reaches_its_goal(session):
    session.wait_for_dispatch("detect-patient")
    intrude(session, "garbage", 4)
    assert_the_real_plan_was_done_once(session)
    logs = node_logs(session)
    for node in ("monitoring", "execution", "decision_support", "high_to_low", "low_to_high", "sim_robot"):
        assert "rejected a message" in logs[node], node
        assert "Traceback" not in logs[node], node
    records = session.records()
    refused = [r for r in records if "rejected" in r]
    assert any(r["rejected"].startswith("not sealed") for r in refused)  # not JSON at all: refused unread
    # a refused message is traced by its size and digest, never its text
    assert all(set(r) == {"t", "topic", "rejected", "size", "digest"} for r in refused)
    # a message over the size limit is one short line in a log and its size in the trace, never its payload
    assert {r["topic"] for r in records if r.get("oversized", 0) >= 5 * 1024 * 1024} == set(TOPICS)  # 5 MB on each
    for node, text in logs.items():
        assert max(map(len, text.splitlines()), default=0) < 4000, node
        assert text.count("rejected a message on /pelea/status") <= 5, node  # a flood is not a flood of lines
    assert max(map(len, session.trace_path().read_text().splitlines())) < 64 * 1024  # a 1 MB body was kept whole


@pytest.mark.parametrize("forgery", list(FORGERIES))
def test_each_forgery_is_refused_and_traced_as_refused(tmp_path, forgery):
    """Each forgery seen to steer a session, in a session of its own: refused, traced as refused, the goal reached
    by the real plan."""
    session = _session(tmp_path, duration=0.3)  # the attack lasts 2 s of the session's 4
    try:
        session.wait_for_dispatch("detect-patient")
        attack = subprocess.run([sys.executable, "-m", "tests.intruder", str(session.runs), "forge", "2", forgery],
                                env=session.env, capture_output=True, text=True, timeout=180)
        assert attack.returncode == 0, attack.stderr
        assert_the_real_plan_was_done_once(session)
        assert "GOAL REACHED (all goals hold after 15 step(s) of plan 1" in session.output()
        forged_topics = {topic for topic, _ in FORGERIES[forgery]}
        rejected = [r for r in session.rejected() if r["topic"] in forged_topics]
        assert forged_topics == {r["topic"] for r in rejected}
        assert all("not sealed" in r["rejected"] for r in rejected)
        assert not [b for b in session.bodies("/pelea/status") if "forged" in b["message"]]
        assert any(f"rejected a message on {topic}: not sealed" in session.output() for topic in forged_topics)
    finally:
        session.close()


def test_replayed_messages_are_refused(session):
    session.wait_for_dispatch("start-training")
    heard = intrude(session, "replay", 1.5)
    assert int(heard.split()[1]) > 5, heard
    assert_the_real_plan_was_done_once(session)
    replays = [r for r in session.rejected() if "replayed" in r["rejected"]]
    assert {"/pelea/status", "/pelea/action_dispatch", "/robot/command"} <= {r["topic"] for r in replays}


def test_a_process_of_the_run_gone_wrong_still_cannot_steer_the_robot(tmp_path):
    """With the run's own secret (a buggy or compromised insider): the nodes' cross-checks hold.

    The first correct-pose takes 6 s, the insider forges while it runs; then patient-left
    makes monitoring ask for a new plan, which decision support must answer although a
    request numbered 10⁹ came first.
    """
    session = _session(tmp_path, "--set", "sim_robot.delay_once=correct-pose=6",
                       "--inject-after", "finish-pose", "patient-left p1")
    try:
        session.wait_for_dispatch("correct-pose")
        intrude(session, "insider", 2)
        assert_the_real_plan_was_done_once(session)
        requests = [r for r in session.records() if r["topic"] == "/pelea/replan_request" and "message" in r]
        forged_at = next(r["t"] for r in requests if r["message"]["body"]["request_id"] == 10**9)
        assert any(r["t"] > forged_at and r["message"]["body"]["request_id"] == 2 for r in requests)
        assert len(session.plans()) >= 2  # the replan after the event was answered
        logs = node_logs(session)
        assert "which monitoring never authorized" in logs["monitoring"]
        assert "is not the step monitoring authorized: not performed" in logs["sim_robot"]
    finally:
        session.close()


def test_a_flood_on_every_topic_leaves_the_session_on_its_plan(session):
    session.wait_for_dispatch("detect-patient")
    report = intrude(session, "flood", 10)
    assert_the_real_plan_was_done_once(session)
    # the trace is complete: every action the robot did is in it, dispatched and with its result
    done = [ident for ident, _ in performed(session)]
    assert [d["dispatch_id"] for d in session.bodies("/pelea/action_dispatch")] == done, report
    assert {r["dispatch_id"] for r in session.bodies("/pelea/action_result")} >= set(done)
