"""The rehabilitation session on a robot of standard ROS 2 parts, through the ``ros`` driver.

The skill robot (``python -m skill_robot``) is a separate process that knows nothing of
pelea: action servers at ``/skill/*`` (``pelea_skills`` actions) and a person tracker
publishing typed topics. Each test starts it on the session's private domain, runs
``pelea run rehabilitation --robot catalogues/rehabilitation/skill_robot.yaml`` and reads
what both sides did: the server's own log of goals, cancels and departures, and the
session's trace.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.system import Session, private_domain_id, session_env

ROOT = Path(__file__).resolve().parents[1]
CATALOGUE = ROOT / "catalogues" / "rehabilitation" / "skill_robot.yaml"
#: The rehabilitation's world: the robot in the gym, the patient in the waiting room.
REHABILITATION = ("--name", "nao", "--zone", "gym", "--person", "p1=waiting-room")


class SkillRobot:
    """``python -m skill_robot`` in its own process group, stopped by the test (SIGTERM, then SIGKILL)."""

    def __init__(self, tmp_path: Path, domain_id: int, *options: str, world: tuple[str, ...] = REHABILITATION) -> None:
        tmp_path.mkdir(parents=True, exist_ok=True)
        self.log_path = tmp_path / "skill-robot.out"
        self._log = open(self.log_path, "wb")
        self.process = subprocess.Popen(
            [sys.executable, "-m", "skill_robot", *world, *options],
            env=session_env(tmp_path / "runs", domain_id), stdout=self._log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, start_new_session=True)
        deadline = time.monotonic() + 60
        while "ready" not in self.output() and time.monotonic() < deadline:
            assert self.process.poll() is None, self.output()
            time.sleep(0.05)
        assert "ready" in self.output(), self.output()

    def output(self) -> str:
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=5)
        self._log.close()


def _sessions(tmp_path: Path, scenario: str, catalogue: Path, world: tuple[str, ...]):
    """A starter of (skill robot with OPTIONS, ``pelea run SCENARIO --robot CATALOGUE`` with ARGS on its domain),
    and what it started, for the fixture to close in reverse."""
    started: list = []

    def start(options: list[str], args: tuple[str, ...] | list[str] = ()) -> tuple[SkillRobot, Session]:
        domain = private_domain_id()
        robot = SkillRobot(tmp_path, domain, *options, world=world)
        started.append(robot)
        session = Session(tmp_path, [scenario, "--robot", str(catalogue), "--timeout", "120", *args], domain_id=domain)
        started.append(session)
        return robot, session

    return start, started


@pytest.fixture()
def skill_session(tmp_path):
    """The skill robot in the rehabilitation's world, then ``pelea run rehabilitation --robot …``."""
    start, started = _sessions(tmp_path, "rehabilitation", CATALOGUE, REHABILITATION)
    yield start
    for each in reversed(started):
        each.close()


def typed_messages(session: Session, topic: str) -> list[tuple[str, object]]:
    """The session's MCAP recording read back with the mcap reader: (schema, decoded message) on ``topic``."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    trace = session.trace_path()
    assert trace is not None
    with open(trace.parent / "session.mcap", "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [(schema.name, message) for schema, channel, _, message in reader.iter_decoded_messages(topics=[topic])]


def results(session: Session) -> list[tuple[str, str, str]]:
    return [(r["step"]["name"], r["status"], r["message"]) for r in session.bodies("/pelea/action_result")]


def test_the_session_reaches_its_goal_through_the_skill_servers(skill_session):
    robot, session = skill_session([])
    assert session.wait(180) == 0, session.output()
    said = robot.output()
    assert "goal /skill/say #1: {'text': 'Hello, p1!'}" in said
    assert "goal /skill/navigate_to #1: {'target': 'gym'}" in said
    assert said.count("succeeded /skill/play_motion") == 4  # the wave and three poses
    assert [name for name, status, _ in results(session) if status == "succeeded"] == session.dispatched()
    assert "GOAL REACHED" in session.output()


def test_a_person_leaving_mid_action_cancels_the_goal_on_its_server_and_the_session_recovers(skill_session):
    robot, session = skill_session(["--skill-duration", "play_motion=1.5", "--leave", "p1@play_motion#3",
                                    "--return-after", "0.3"])
    assert session.wait(180) == 0, session.output()
    said = robot.output()
    assert "p1 left" in said
    assert "canceled /skill/play_motion #3" in said  # the server saw the cancel of the goal in flight
    # The server's feedback (50 Hz) is the robot node's progress line, at most one a second per goal.
    log = (session.trace_path().parent / "logs" / "sim_robot.log").read_text()
    progress = [line for line in log.splitlines() if "progress of perform-pose on /skill/play_motion: {'progress': " in line]
    assert 1 <= len(progress) <= 2 * said.count("goal /skill/play_motion #"), progress
    reasons = [r["reason"] for r in session.bodies("/pelea/replan_request")]
    assert any("patient-left p1" in r and "during (execute-pose nao p1 s1 e1), which is stopped" in r
               for r in reasons), reasons
    names = session.dispatched()
    stopped = names.index("search-patient") - 1
    assert names[stopped] == "execute-pose"
    restarted = names[names.index("restore-island-2") + 1:]  # the exercise island starts again
    assert restarted.count("execute-pose") == 3  # all of the exercise's poses (pose-number e1 = 3)
    assert restarted[-1] == "finish-exercise"
    # The recording holds the robot's own typed topic: the tracker listing p1, then not, then again.
    tracked = typed_messages(session, "/humans/persons/tracked")
    assert tracked[0][0] == "pelea_skills/msg/IdsList"
    seen = [tuple(message.ids) for _, message in tracked]
    first_gone = seen.index((), seen.index(("p1",)))
    assert ("p1",) in seen[first_gone:]  # back after the search


def test_an_aborted_goal_is_a_failed_action_with_the_servers_reason_and_is_replanned(skill_session):
    robot, session = skill_session(["--fail", "play_motion#2"])
    assert session.wait(180) == 0, session.output()
    failed = [(name, message) for name, status, message in results(session) if status == "failed"]
    assert failed == [("execute-pose", "perform-pose: /skill/play_motion aborted: commanded failure (play_motion#2)")]
    assert "aborted /skill/play_motion #2" in robot.output()


def test_a_goal_that_never_ends_is_cancelled_at_its_time_out_and_the_session_goes_on(skill_session):
    robot, session = skill_session(["--hang", "look_at#2"], ["--set", "monitoring.action_timeout=3",
                                                              "--set", "execution.action_timeout=3"])
    assert session.wait(180) == 0, session.output()
    assert "canceled /skill/look_at #2" in robot.output()
    assert "GOAL REACHED" in session.output()


def test_a_missing_action_server_ends_the_run_at_once_in_one_line(tmp_path):
    session = Session(tmp_path, ["rehabilitation", "--robot", str(CATALOGUE), "--set", "sim_robot.server_wait=2",
                                 "--timeout", "120"])
    try:
        code = session.wait(90)
    finally:
        session.close()
    assert code != 0
    lines = [line for line in session.output().splitlines() if "not there after 2 s" in line]
    assert len(lines) == 1, session.output()
    assert "action server /skill/say (pelea_skills/action/Say)" in lines[0]
    assert "could not start" in session.output()


def test_a_wrong_field_in_the_robot_catalogue_is_refused_before_anything_starts(tmp_path):
    bad = tmp_path / "robot.yaml"
    bad.write_text(CATALOGUE.read_text().replace("goal: {target: \"{place}\"}", "goal: {place: \"{place}\"}"))
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--robot", str(bad)],
                          env=session_env(tmp_path / "runs", private_domain_id()), capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert f"{bad}:" in done.stderr and "NavigateTo_Goal has no field 'place'" in done.stderr, done.stderr
    assert not list((tmp_path / "runs").glob("*"))  # no run folder, no node


def test_the_ros_driver_refuses_injected_events_before_the_run(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--robot", str(CATALOGUE),
                           "--inject-after", "correct-pose", "patient-left p1"],
                          env=session_env(tmp_path / "runs", private_domain_id()), capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert "a ROS 2 robot's own sensors" in done.stderr


def test_two_robots_in_one_use_case_each_get_only_their_own_steps_and_a_departure_is_recovered(tmp_path):
    """The two-robots scenario: a NAO greets and plays, a carrier fetches the ball, each a skill robot in
    its own namespace; the child leaves during the game (the NAO's goal is cancelled) and comes back."""
    domain = private_domain_id()
    nao = SkillRobot(tmp_path / "nao", domain, "--namespace", "nao", "--zone", "playroom1", "--person", "c1=hall",
                     "--skill-duration", "play_motion=1.5", "--leave", "c1@play_motion#2", "--return-after", "0.3")
    tiago = SkillRobot(tmp_path / "tiago", domain, "--namespace", "tiago", "--name", "tiago", "--zone", "dock")
    session = Session(tmp_path, ["two-robots", "--robot", str(ROOT / "catalogues" / "two-robots" / "skill_robots.yaml"),
                                 "--timeout", "120"], domain_id=domain)
    try:
        assert session.wait(180) == 0, session.output()
    finally:
        for each in (session, tiago, nao):
            each.close()
    at_nao, at_tiago = nao.output(), tiago.output()
    assert "goal /nao/skill/say #1: {'text': 'Hello, c1!'}" in at_nao
    assert "goal /tiago/skill/navigate_to #1: {'target': 'store1'}" in at_tiago
    assert "goal /tiago/skill/navigate_to #2: {'target': 'playroom1'}" in at_tiago
    # each robot only its own commands
    assert "goal /nao/skill/navigate_to" not in at_nao and "goal /tiago/skill/look_for_human" not in at_tiago
    assert "canceled /nao/skill/play_motion #2" in at_nao
    names = session.dispatched()
    assert names.index("fetch-item") < names.index("bring-item") < names.index("call-child-back")
    assert names[-1] == "play-game"


def test_ctrl_c_cancels_the_goal_in_flight_on_the_robots_server(skill_session):
    """A real robot must not go on moving for a session that has ended: Ctrl-C cancels its goal first."""
    import os
    import signal

    robot, session = skill_session(["--hang", "play_motion#2"])
    deadline = time.monotonic() + 120
    while "goal /skill/play_motion #2" not in robot.output() and time.monotonic() < deadline:
        assert session.process.poll() is None, session.output()
        time.sleep(0.05)
    assert "goal /skill/play_motion #2" in robot.output(), session.output()
    os.killpg(session.process.pid, signal.SIGINT)  # Ctrl-C in the terminal: the whole process group
    assert session.wait(60) == 130, session.output()
    deadline = time.monotonic() + 10
    while "canceled /skill/play_motion #2" not in robot.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert "canceled /skill/play_motion #2" in robot.output()


#: The blocks game's table (the paper's Figure 11): c on a, b alone; the child plays with the robot.
BLOCKS = ("--name", "nao", "--person", "child", "--block", "a=table", "--block", "c=a", "--block", "b=table")
BLOCKS_CATALOGUE = ROOT / "catalogues" / "blocks-game" / "skill_robot.yaml"


@pytest.fixture()
def blocks_session(tmp_path):
    """The skill robot at its table of blocks, then ``pelea run blocks-game --robot …``."""
    start, started = _sessions(tmp_path, "blocks-game", BLOCKS_CATALOGUE, BLOCKS)
    yield start
    for each in reversed(started):
        each.close()


def test_the_blocks_game_is_played_through_the_skill_servers_the_child_moving_when_asked(blocks_session):
    robot, session = blocks_session([])
    assert session.wait(180) == 0, session.output()
    said = robot.output()
    moves = [line.split(": ", 1)[1] for line in said.splitlines() if "goal /skill/manipulate" in line]
    # the child's moves are asked of the child, the robot's are its own; each one the table allowed
    assert moves[0] == "{'agent': 'child', 'verb': 'pick', 'object': 'c', 'target': ''}"
    assert {eval(move)["agent"] for move in moves} == {"child", "nao"}
    assert "aborted" not in said
    assert "goal /skill/say #1: {'text': \"Let's build a tower together!\"}" in said
    assert [name for name, status, _ in results(session) if status == "succeeded"] == session.dispatched()
    assert "GOAL REACHED (all goals hold after 10 step(s) of plan 1; 0 replan(s))" in session.output()
    # The table's own topic is in the recording, typed: the last scene is the tower a on b on c.
    scenes = typed_messages(session, "/scene/table")
    assert scenes[0][0] == "pelea_skills/msg/TableScene"
    last = scenes[-1][1]
    assert sorted((p.id, p.zone) for p in last.stacked) == [("a", "b"), ("b", "c")]
    assert list(last.on_table) == ["c"] and sorted(last.free_hands) == ["child", "nao"]


def test_a_tower_knocked_over_mid_move_is_seen_on_the_table_and_the_game_is_replanned_to_its_goal(blocks_session):
    """The paper's section 6: the blocks fall; no event, no restorer: the sensed table differs from the
    prediction, and monitoring plans again from what it sees."""
    robot, session = blocks_session(["--topple", "c@manipulate#5"])
    assert session.wait(180) == 0, session.output()
    assert "c was knocked over: c, b on the table" in robot.output()
    reasons = [r["reason"] for r in session.bodies("/pelea/replan_request")]
    assert any("mismatch after (pick-up a child)" in r and "-(on b c)" in r for r in reasons), reasons
    names = session.dispatched()
    assert names.count("stack") == 3  # b on c built once more after it fell, then a on b
    assert names[-1] == "finish-exercise"
    assert "GOAL REACHED" in session.output()


@pytest.mark.parametrize(("options", "on_robot"), [
    (["--fail", "manipulate#3"], "aborted /skill/manipulate #3: commanded failure (manipulate#3)"),
    (["--hang", "manipulate#2"], "canceled /skill/manipulate #2"),
], ids=["a move fails", "a move never ends"])
def test_a_move_that_fails_or_never_ends_is_replanned_and_the_game_reaches_its_goal(blocks_session, options, on_robot):
    robot, session = blocks_session(options, ("--set", "monitoring.action_timeout=3", "--set", "execution.action_timeout=3"))
    assert session.wait(240) == 0, session.output()
    assert on_robot in robot.output()
    assert "GOAL REACHED" in session.output()
    assert session.dispatched()[-1] == "finish-exercise"
