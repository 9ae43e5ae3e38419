"""The robot's script for a test session: the actions that fail or take longer on their first run.

Read by the robot (``sim_robot.fail_once``, ``sim_robot.delay_once``, ``sim_robot.clock``) and by
``pelea run`` before anything starts, so that a misspelt action is refused then: a failure test
whose failure never happens would pass without it.
"""

from __future__ import annotations


def names(text: str) -> set[str]:
    """``"correct-pose, greet-patient"`` -> the names."""
    return {part.strip() for part in text.split(",") if part.strip()}


def delays(text: str) -> dict[str, float]:
    """``"execute-pose=5, correct-pose=1"`` -> extra seconds for the first run of each action
    (ValueError naming the part that is not ``action=seconds``, seconds a number from 0)."""
    found = {}
    for part in names(text):
        name, _, seconds = part.partition("=")
        try:
            value = float(seconds)
        except ValueError:
            value = -1.0
        if not name.strip() or not value >= 0 or value == float("inf"):
            raise ValueError(f"'{part}' is not action=seconds (seconds a number from 0)")
        found[name.strip()] = value
    return found


#: The robot's parameters that name actions of the domain, and how to read them.
ACTION_SCRIPTS = {"fail_once": names, "delay_once": delays}
