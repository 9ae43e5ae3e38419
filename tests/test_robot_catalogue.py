"""The robot catalogue (how a ROS 2 robot performs each command, what its topics mean), without DDS.

Read and checked against the real interface types (the project's ``pelea_skills``,
the wheels' ``std_msgs`` and ``sensor_msgs``): every slip is one line at its line
before a robot is sent anything, and the sensor rules give the readings a user
expects from a tracked list, a person gone from it, a battery running low.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pelea_py.core.robot_catalogue import RobotCatalogue, RobotCatalogueError
from pelea_py.ros.interface_types import InterfaceError, fill, import_type, load_checked, plain

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "catalogues" / "rehabilitation" / "skill_robot.yaml"

SAY = """\
format: 1
commands:
  say:
    args: [text]
    action: /skill/say
    type: pelea_skills/action/Say
    goal: {text: "{text}"}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "robot.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("text, line, words", [
    (SAY.replace("{text: \"{text}\"}", "{txt: \"{text}\"}"), 7, "Goal has no field 'txt' (fields: text)"),
    (SAY.replace("pelea_skills/action/Say", "pelea_skills/action/Sing"), 6, "has no action 'Sing'"),
    (SAY.replace("pelea_skills/action/Say", "no_such_pkg/action/Say"), 6, "no ROS 2 package 'no_such_pkg'"),
    (SAY.replace("pelea_skills/action/Say", "pelea_skills/Say"), 6, "is not a ROS 2 action type name"),
    (SAY.replace("/skill/say", "/skill/say-it"), 5, "is not a ROS 2 name"),
    (SAY.replace("{text: \"{text}\"}", "{text: \"{words}\"}"), 7, "uses {words}, which is not one of its args"),
    (SAY + "    colour: red\n", 8, "unknown key 'colour' in command 'say'"),
    (SAY.replace("goal: {text: \"{text}\"}", "goal: {text: \"{text}\"}\n    succeeded: {field: code, equals: 0}"),
     8, "the result of pelea_skills/action/Say has no field 'code'"),
    (SAY.replace("    action: /skill/say\n", "    action: /skill/say\n    topic: /speech\n"), 3, "either an action"),
    ("format: 1\ncommands:\n  move:\n    args: [place]\n    action: /skill/play_motion\n    type: "
     "pelea_skills/action/PlayMotion\n    goal: {motion: \"{place}\", speed: fast}\n", 7,
     "move.speed: 'fast' cannot be a double"),
    (SAY + "sensors:\n  - topic: /tracked\n    type: pelea_skills/msg/IdsList\n    each: idz\n    reading: seen\n",
     11, "IdsList has no field 'idz'"),
    (SAY + "sensors:\n  - topic: /battery\n    type: sensor_msgs/msg/BatteryState\n    when: {field: percentage, "
     "below: low}\n    reading: battery-low\n", 11, "below and above compare with a number"),
    (SAY + "sensors:\n  - topic: /places\n    type: pelea_skills/msg/Placements\n    each: placements\n"
     "    reading: in-zone\n    args: [\"{item.room}\"]\n", 13, "have no field 'room'"),
])
def test_a_slip_in_a_robot_catalogue_is_one_line_at_its_line(tmp_path, text, line, words):
    path = write(tmp_path, text)
    with pytest.raises(RobotCatalogueError) as caught:
        load_checked(str(path))
    message = str(caught.value)
    assert message.startswith(f"{path}:{line}: "), message
    assert words in message
    assert "\n" not in message


def test_the_shipped_skill_robot_catalogue_is_good_and_binds_every_command_the_rehabilitation_sends():
    from pelea_py.core.catalogue import HighToLow

    catalogue = load_checked(str(SHIPPED))
    sent = HighToLow(ROOT / "catalogues" / "rehabilitation" / "high_to_low.yaml").commands_sent()
    catalogue.check_commands(sent)
    assert {"say", "navigate", "perform-pose", "look-around"} <= set(sent)


def test_a_command_highToLow_sends_without_an_entry_is_named(tmp_path):
    catalogue = RobotCatalogue(write(tmp_path, SAY))
    with pytest.raises(RobotCatalogueError, match="command 'navigate' \\(sent by highToLow\\) has no entry here"):
        catalogue.check_commands({"say": 1, "navigate": 1})
    with pytest.raises(RobotCatalogueError, match="highToLow sends 'say' with 2 argument"):
        catalogue.check_commands({"say": 2})


def test_goal_values_come_from_the_commands_arguments_and_fill_the_typed_goal():
    catalogue = load_checked(str(SHIPPED))
    values = catalogue.binding("perform-pose").values(["e1"])
    goal = fill(import_type("pelea_skills/action/PlayMotion").Goal(), values, "perform-pose")
    assert (goal.motion, list(goal.args), goal.speed) == ("e1", [], 0.8)
    assert catalogue.binding("say").values(["Hello, p1!"]) == {"text": "Hello, p1!"}
    with pytest.raises(ValueError, match="takes 1 argument"):
        catalogue.binding("say").values([])


def test_nested_messages_and_numbers_are_filled_by_their_types_and_a_wrong_one_is_named():
    stamped = fill(import_type("geometry_msgs/msg/PoseStamped")(),
                   {"header": {"frame_id": "map"}, "pose": {"position": {"x": "1.5", "y": 2}}}, "goal")
    assert (stamped.header.frame_id, stamped.pose.position.x, stamped.pose.position.y) == ("map", 1.5, 2.0)
    with pytest.raises(InterfaceError, match="goal.pose.position.w: Point has no field 'w'"):
        fill(import_type("geometry_msgs/msg/PoseStamped")(), {"pose": {"position": {"w": 1}}}, "goal")
    with pytest.raises(InterfaceError, match="cannot be a int32"):
        fill(import_type("std_msgs/msg/Int32")(), {"data": "three"}, "goal")


GOAL_POSE = """\
format: 1
commands:
  navigate:
    args: [place]
    topic: /goal_pose
    type: geometry_msgs/msg/PoseStamped
    message: {header: {frame_id: map}, pose: {position: "{place}"}}
    values:
      place:
        gym: {x: 2.0, y: 1.5}
        entrance: {x: 0.0, y: -1.0}
    done: {after: 1.0}
"""


def test_a_values_table_turns_a_place_name_into_a_pose_and_every_entry_is_checked(tmp_path):
    catalogue = load_checked(str(write(tmp_path, GOAL_POSE)))
    binding = catalogue.binding("navigate")
    pose = fill(import_type("geometry_msgs/msg/PoseStamped")(), binding.values(["gym"]), "navigate")
    assert (pose.header.frame_id, pose.pose.position.x, pose.pose.position.y) == ("map", 2.0, 1.5)
    with pytest.raises(ValueError, match="place 'kitchen' has no entry in its values \\(entries: entrance, gym\\)"):
        binding.values(["kitchen"])
    bad = write(tmp_path, GOAL_POSE.replace("entrance: {x: 0.0, y: -1.0}", "entrance: {x: 0.0, w: -1.0}"))
    with pytest.raises(RobotCatalogueError,
                       match="robot.yaml:7: .*Point has no field 'w' .*\\(with place = entrance from its values\\)"):
        load_checked(str(bad))


def sensor_catalogue(tmp_path: Path) -> RobotCatalogue:
    return load_checked(str(write(tmp_path, SAY + """\
sensors:
  - topic: /humans/persons/tracked
    type: pelea_skills/msg/IdsList
    each: ids
    reading: person-tracker/detected
    args: [nao, "{item}"]
  - topic: /humans/persons/tracked
    type: pelea_skills/msg/IdsList
    gone: ids
    reading: person-tracker/left-zone
    args: ["{item}"]
  - topic: /humans/placements
    type: pelea_skills/msg/Placements
    each: placements
    reading: in-zone
    args: ["{item.id}", "{item.zone}"]
  - topic: /battery
    type: sensor_msgs/msg/BatteryState
    when: {field: percentage, below: 0.2}
    reading: battery-low
    args: [nao]
""")))


def test_sensor_rules_read_tracked_persons_those_gone_zones_and_a_threshold(tmp_path):
    rules = sensor_catalogue(tmp_path).sensors
    tracked, gone, zones, battery = rules
    ids = import_type("pelea_skills/msg/IdsList")
    seen: set[str] = set()
    both = plain(ids(ids=["p1", "p2"]))
    assert [(r.reading, r.args) for r in tracked.readings(both, set())] == [
        ("person-tracker/detected", ["nao", "p1"]), ("person-tracker/detected", ["nao", "p2"])]
    assert gone.readings(both, seen) == []  # nobody has left yet
    only_p2 = plain(ids(ids=["p2"]))
    assert [(r.reading, r.args) for r in gone.readings(only_p2, seen)] == [("person-tracker/left-zone", ["p1"])]
    assert gone.readings(both, seen) == []  # back again
    placement = import_type("pelea_skills/msg/Placement")
    where = plain(import_type("pelea_skills/msg/Placements")(placements=[placement(id="p1", zone="gym")]))
    assert [(r.reading, r.args) for r in zones.readings(where, set())] == [("in-zone", ["p1", "gym"])]
    state = import_type("sensor_msgs/msg/BatteryState")
    assert [r.reading for r in battery.readings(plain(state(percentage=0.1)), set())] == ["battery-low"]
    assert battery.readings(plain(state(percentage=0.9)), set()) == []


def test_pelea_check_reads_a_robot_catalogue_and_says_its_slip_in_one_line(tmp_path):
    bad = write(tmp_path, SHIPPED.read_text().replace("goal: {text: \"{text}\"}", "goal: {txt: \"{text}\"}"))
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", "rehabilitation", "--robot", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert done.stderr.strip().count("\n") == 0, done.stderr
    assert f"{bad}:" in done.stderr and "has no field 'txt'" in done.stderr
    good = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", "rehabilitation", "--robot", str(SHIPPED)],
                          capture_output=True, text=True, timeout=120)
    assert good.returncode == 0, good.stderr
    assert "robot catalogue" in good.stdout
