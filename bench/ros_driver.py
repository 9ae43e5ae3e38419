"""The ``ros`` driver beside the ``sim`` driver: how soon a robot is given the corrective goal after an event.

With the ``ros`` driver the event is the robot's own: the skill robot's person tracker
stops listing the patient (``--leave p1@play_motion#3``, at the start of the second
pose), and the figure is from that moment to the skill robot accepting the corrective
action's first goal (``search-patient``'s "p1, where are you?" on ``/skill/say``): the
tracker's message, the ros driver's readings, lowToHigh, monitoring stopping the pose and
asking for a plan, decision support, execution, highToLow, the robot node, the goal to
the server. With the ``sim`` driver, in the same run, the event is ``patient-left p1``
published on ``/robot/events`` after the same step's dispatch, with ``monitoring.stop_on_event`` as
``--robot`` sets it, and the figure is from it to the corrective command on ``/robot/command``
(the simulated robot has no server). The ``ros`` runs also give the span the ``sim`` one
measures — from the tracker's change to the corrective command on ``/robot/command``, as the
run's trace heard it — so what the goal's way to its server adds is seen apart.

``python -m bench.ros_driver`` writes ``bench/results/ros-driver-*.json``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.many_sessions import event_to_command
from bench.replan import summary
from bench.saved import save
from bench.sessions import ours
from pelea_py.core import topics

ROOT = Path(__file__).resolve().parents[1]
CATALOGUE = ROOT / "catalogues" / "rehabilitation" / "skill_robot.yaml"


def _env(domain: int, runs: Path) -> dict[str, str]:
    return {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_DOMAIN_ID": str(domain),
            "PELEA_RUNS_DIR": str(runs), "PYTHONUNBUFFERED": "1"}


def _stamped(text: str, words: str) -> float | None:
    """The time on the first line of the skill robot's output that holds ``words``."""
    for line in text.splitlines():
        stamp, _, rest = line.partition(" ")
        if words in rest:
            return float(stamp)
    return None


def _records(runs: Path) -> list[dict]:
    path = sorted(runs.glob("*/trace.jsonl"))[0]
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def ros_once(folder: Path, domain: int) -> tuple[float | None, float | None]:
    """Seconds from the patient leaving the skill robot's tracker to its accepting the corrective goal, and
    to the corrective command on /robot/command (what the sim driver's figure spans)."""
    env = _env(domain, folder / "runs")
    with open(folder / "robot.out", "wb") as out:
        robot = subprocess.Popen([sys.executable, "-m", "skill_robot", "--name", "nao", "--zone", "gym", "--person",
                                  "p1=waiting-room", "--skill-duration", "play_motion=1.0", "--leave",
                                  "p1@play_motion#3", "--return-after", "0.3"], env=env, stdout=out,
                                 stderr=subprocess.STDOUT, start_new_session=True)
        try:
            subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--robot", str(CATALOGUE),
                            "--timeout", "120"], env=env, capture_output=True, timeout=180, check=True)
        finally:
            robot.terminate()
            try:
                robot.wait(timeout=10)
            except subprocess.TimeoutExpired:
                robot.kill()
                robot.wait(timeout=5)
    said = (folder / "robot.out").read_text()
    left, goal = _stamped(said, "p1 left"), _stamped(said, "accepted /skill/say: {'text': 'p1, where are you?'}")
    if left is None:
        return None, None
    commands = [t for t, body in ours(_records(folder / "runs"), topics.ROBOT_COMMAND)
                if body["step"]["name"] == "search-patient" and t > left]
    return (goal - left if goal is not None else None), (commands[0] - left if commands else None)


def sim_once(folder: Path, domain: int) -> tuple[float | None, None]:
    """Seconds from ``patient-left p1`` on /robot/events to the corrective command, with the simulated robot."""
    subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set",
                    "sim_robot.command_duration=0.3", "--set", "monitoring.stop_on_event=true",  # as --robot sets it
                    "--inject-after", "execute-pose#2", "patient-left p1",
                    "--timeout", "120"], env=_env(domain, folder / "runs"), capture_output=True, timeout=180,
                   check=True)
    return event_to_command(_records(folder / "runs")), None


def run(repetitions: int = 10, domain: int = 61, echo=print) -> dict:
    seconds: dict[str, list[float]] = {"ros": [], "ros_command": [], "sim": []}
    missing = dict.fromkeys(seconds, 0)
    for number in range(repetitions):
        for name, once in (("ros", ros_once), ("sim", sim_once)):  # alternated, so that load falls on both
            with tempfile.TemporaryDirectory(prefix=f"bench-{name}-") as folder:
                values = dict(zip((name, f"{name}_command"), once(Path(folder), domain)))
            for key, value in values.items():
                if key not in seconds:
                    continue
                if value is None:
                    missing[key] += 1
                else:
                    seconds[key].append(value)
            shown = {key: None if value is None else round(value * 1000, 1) for key, value in values.items() if key in seconds}
            echo(f"{name} {number + 1}/{repetitions}: {shown} ms")
    return {driver: {**(summary(values) if values else {"n": 0}), "missing": missing[driver]}
            for driver, values in seconds.items()}


def main() -> int:
    repetitions = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    save("ros-driver", {"date": time.strftime("%Y-%m-%d %H:%M:%S"), "repetitions": repetitions, **run(repetitions)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
