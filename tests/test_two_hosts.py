"""The robot on its own host: the robot side in one network namespace, the server side in another.

The test makes the two "hosts" itself (as root): two network namespaces joined by a
veth pair with private addresses (10.231.x.1/.2 inside the sandbox, nothing leaves the
machine), removed after. Discovery between them is ``ROS_STATIC_PEERS`` only; each
side has its own runs folder (no shared file system but the model and the key file
a user copies). The link is taken down by setting one end of the pair down.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from bench.hosts import Hosts, HostsUnavailable, two_hosts
from pelea_py.ros.seal import make_key
from tests.system import Session, alive, private_domain_id

pytestmark = pytest.mark.skipif(shutil.which("ip") is None or os.geteuid() != 0,
                                reason="needs root and iproute2 to make network namespaces")

SERVER_NODES = {"monitoring", "decision_support", "execution"}
ROBOT_NODES = {"sim_robot", "high_to_low", "low_to_high"}


@pytest.fixture()
def hosts() -> Iterator[Hosts]:
    try:
        with two_hosts() as made:
            yield made
    except HostsUnavailable as error:
        pytest.skip(str(error))


def _sides(tmp_path: Path, hosts: Hosts, session: str, extra: list[str], inject: bool = True) -> tuple[Session, Session]:
    """The same command on both hosts, each with its own runs folder and a copy of the key."""
    key = make_key(tmp_path / "pair.key")
    shared = ["rehabilitation", "--session", session, "--set", "sim_robot.command_duration=0.5", *extra]
    robot_key = tmp_path / "robot-host" / "pair.key"
    robot_key.parent.mkdir()
    shutil.copy2(key, robot_key)  # what the user does with scp
    domain = private_domain_id()  # both sides compute the same one anyway; this keeps it private to the test
    robot = Session(tmp_path / "robot-host", [*shared, "--side", "robot", "--peer", hosts.server_address,
                                              "--key", str(robot_key)], prefix=hosts.run_in(hosts.robot),
                    domain_id=domain)
    server = Session(tmp_path / "server-host", [*shared, "--side", "server", "--peer", hosts.robot_address,
                                                "--key", str(key),
                                                *(["--inject-after", "correct-pose", "patient-left p1"] if inject else [])],
                     prefix=hosts.run_in(hosts.server), domain_id=domain)
    return server, robot


@contextlib.contextmanager
def _ended(hosts: Hosts, *sessions: Session) -> Iterator[None]:
    """The link back up and every session stopped, whatever the test found."""
    try:
        yield
    finally:
        hosts.link(up=True)
        for session in sessions:
            session.close()


def _logs(session: Session) -> set[str]:
    return {p.stem for p in session.runs.glob("*/logs/*.log")} - {"reaper"}


def test_a_session_split_over_two_hosts_recovers_and_survives_a_short_link_loss(tmp_path, hosts):
    server, robot = _sides(tmp_path, hosts, "split-short", ["--set", "execution.action_timeout=5"])
    with _ended(hosts, server, robot):
        server.wait_for_dispatch("start-training", timeout=120)
        hosts.link(up=False)
        time.sleep(7.0)  # longer than the action's time-out: the session waits, it does not replan for it
        hosts.link(up=True)
        assert server.wait(180) == 0, server.output()
        assert robot.wait(60) == 0, robot.output()
    assert _logs(server) == SERVER_NODES and _logs(robot) == ROBOT_NODES  # each host ran its side only
    for side, other in ((server, "the robot side"), (robot, "the server side")):
        said = side.output()
        assert re.search(rf"link to {other} lost: nothing heard for [\d.]+ s", said), said
        assert f"link to {other} back after" in said, said
        assert "GOAL REACHED" in said, said
    results = server.bodies("/pelea/action_result")
    assert not [r for r in results if "time" in r.get("message", "") and "out" in r.get("message", "")], results
    replans = [p["reason"] for p in server.bodies("/pelea/replan_request")]
    assert any("patient-left" in reason for reason in replans), replans  # the event, sensed on the robot's host
    assert not any("timeout" in reason or "no action result" in reason for reason in replans), replans
    assert robot.dispatched() == server.dispatched()  # the robot's host heard every step, the recovery's too


def test_a_link_lost_for_long_ends_both_sides_cleanly(tmp_path, hosts):
    server, robot = _sides(tmp_path, hosts, "split-long", ["--set", "sim_robot.command_duration=1.0"], inject=False)
    with _ended(hosts, server, robot):
        server.wait_for_dispatch("greet-patient", timeout=120)
        # pelea inject from a second terminal on the server reaches the robot on its own host
        injected = subprocess.run([*hosts.run_in(hosts.server), sys.executable, "-m", "pelea_py.cli",
                                   "inject", "patient-left", "p1"], env=server.env, capture_output=True, text=True,
                                  timeout=60)
        assert injected.returncode == 0, injected.stdout + injected.stderr
        server.wait_for(lambda: any("patient-left" in r["reason"] for r in server.bodies("/pelea/replan_request")),
                        60, "the replan for the injected event")
        hosts.link(up=False)  # and not back before both have given up
        assert server.wait(120) == 7, server.output()
        assert robot.wait(120) == 7, robot.output()
    for side, last in ((server, "the robot side has not been heard for"), (robot, "the server side has not been heard for")):
        failed = [line for line in side.output().splitlines() if line.startswith("FAILED")]
        assert len(failed) == 1 and last in failed[0], side.output()
    robot_stopped = "the robot is stopped" in robot.output()
    assert robot_stopped, robot.output()
    for side in (server, robot):
        for name, pid in side.node_pids().items():
            deadline = time.monotonic() + 30
            while alive(pid) and time.monotonic() < deadline:
                time.sleep(0.1)
            assert not alive(pid), f"{name} outlived its side's end"
