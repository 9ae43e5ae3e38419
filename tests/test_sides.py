"""A split run's parts that need no second host: the link watch, the session id, the key, the options."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from pelea_py.app.sides import Split, SplitError
from pelea_py.core.link import LinkWatch
from pelea_py.ros.seal import SecretError, make_key, read_secret

ROOT = Path(__file__).resolve().parent.parent


def test_a_short_silence_is_said_once_and_its_end_too_and_stops_the_session_clock():
    watch = LinkWatch("the robot side", lost_after=2.0, give_up_after=15.0)
    assert watch.check(100.0) is None and watch.given_up(1000.0) is None  # never heard yet: nothing lost
    watch.heard(100.0)
    assert watch.check(101.9) is None
    assert watch.check(102.0) == "link to the robot side lost: nothing heard for 2.0 s; waiting up to 15 s"
    assert watch.check(103.0) is None  # said once per loss
    assert watch.paused(104.0) == pytest.approx(4.0)  # the clock stopped at the last heartbeat
    assert watch.heard(105.0) == "link to the robot side back after 5.0 s of silence: going on"
    assert watch.paused(200.0) == pytest.approx(5.0)  # the loss ended: its silence stays subtracted
    assert watch.heard(200.5) is None  # heard in time: nothing to say


def test_a_long_silence_gives_the_session_up():
    watch = LinkWatch("the server side", lost_after=2.0, give_up_after=15.0)
    watch.heard(10.0)
    assert watch.given_up(24.9) is None
    assert watch.given_up(25.0) == "the server side has not been heard for 15 s (link lost)"


def test_a_session_id_runs_once_from_a_runs_folder_and_both_sides_agree_on_the_domain(tmp_path):
    key = make_key(tmp_path / "k")
    split = Split("server", "10.231.0.2", key, "room1-morning")
    split.claim_session(tmp_path / "runs")
    with pytest.raises(SplitError, match="already run from"):
        Split("server", "10.231.0.2", key, "room1-morning").claim_session(tmp_path / "runs")
    assert Split("robot", "10.231.0.1", key, "room1-morning").domain_id() == split.domain_id()
    assert Split("robot", "10.231.0.1", key, "room1-evening").domain_id() != split.domain_id()


@pytest.mark.parametrize(("side", "peer", "session", "says"), [
    ("robot", "robot.local", "s1", "--peer 'robot.local' is not an IP address"),
    ("robot", "10.0.0.2", "two words", "--session 'two words': letters, digits"),
    ("arm", "10.0.0.2", "s1", "--side arm: one of server, robot"),
])
def test_a_split_that_cannot_work_is_refused_in_one_line(tmp_path, side, peer, session, says):
    with pytest.raises(SplitError, match=says.replace("(", r"\(").replace("'", "'")):
        Split(side, peer, tmp_path / "k", session)


def test_a_key_is_owner_only_and_never_overwritten(tmp_path):
    key = make_key(tmp_path / "pair.key")
    assert stat.S_IMODE(os.stat(key).st_mode) == 0o600 and len(read_secret(key)) == 32
    with pytest.raises(SecretError, match="already exists"):
        make_key(key)


def _pelea(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=120)


def test_pelea_run_says_what_a_side_is_missing_before_starting_anything(tmp_path):
    done = _pelea("run", "rehabilitation", "--side", "robot", "--peer", "10.0.0.1", "--runs-dir", "runs", cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.strip().splitlines() == [
        "pelea run: --side robot needs --key, --session (the same session and key on both hosts)"], done.stderr
    assert not (tmp_path / "runs").exists()
    done = _pelea("run", "rehabilitation", "--session", "s1", cwd=tmp_path)
    assert done.returncode == 2 and "--session only with --side server|robot" in done.stderr


def test_pelea_pair_makes_the_key_and_a_world_readable_one_is_refused_by_the_run(tmp_path):
    done = _pelea("pair", "room1.key", cwd=tmp_path)
    assert done.returncode == 0 and "Copy it to the other host" in done.stdout, done.stderr
    (tmp_path / "room1.key").chmod(0o644)
    done = _pelea("run", "rehabilitation", "--side", "server", "--peer", "10.0.0.2", "--key", "room1.key",
                  "--session", "s1", "--runs-dir", "runs", cwd=tmp_path)
    assert done.returncode == 2 and "room1.key: the run's secret must be a file of yours only you can read" \
        in done.stderr, done.stderr
    assert not (tmp_path / "runs").exists()  # refused before anything was made
