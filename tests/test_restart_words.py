"""What the robot says when a phase restarts or the flow resumes: the catalogue's words for the bookkeeping.

An island's restorer and ``resume-nominal-flow`` are the architecture's: given no words they
are acknowledged at once, with nothing sent to the robot; given words in ``high_to_low.yaml``
the robot says them, and the session goes on as before.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

from tests.system import session_to_its_goal

ROOT = Path(__file__).resolve().parent.parent
EVENT_AT_CORRECT_POSE = ["--set", "sim_robot.command_duration=0.05", "--inject-after", "correct-pose", "patient-left p1"]
WORDS = {"restore-island-2": {"parameters": [], "commands": [{"command": "say", "args": ["Let's start this exercise again."]}]},
         "resume-nominal-flow": {"parameters": [], "commands": [{"command": "say", "args": ["Where were we?"]}]}}


def test_the_robot_says_the_catalogue_s_words_when_an_exercise_restarts(tmp_path):
    catalogue = tmp_path / "catalogue"
    shutil.copytree(ROOT / "catalogues" / "rehabilitation", catalogue)
    high = yaml.safe_load((catalogue / "high_to_low.yaml").read_text())
    high["actions"].update(WORDS)
    (catalogue / "high_to_low.yaml").write_text(yaml.safe_dump(high, sort_keys=False))
    run = session_to_its_goal(tmp_path, ["rehabilitation", "--catalogue", str(catalogue), *EVENT_AT_CORRECT_POSE])
    commands = {c["step"]["name"]: c["commands"] for c in run.bodies("/robot/command")}
    assert commands["restore-island-2"] == [{"command": "say", "args": ["Let's start this exercise again."]}]
    feedback = {f["step"]["name"]: f["status"] for f in run.bodies("/robot/feedback")}
    assert feedback["restore-island-2"] == "succeeded"


def test_without_words_the_bookkeeping_sends_the_robot_nothing(tmp_path):
    run = session_to_its_goal(tmp_path, ["rehabilitation", *EVENT_AT_CORRECT_POSE])
    commands = {c["step"]["name"]: c["commands"] for c in run.bodies("/robot/command")}
    assert commands["restore-island-2"] == []
