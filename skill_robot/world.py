"""The skill robot's world without ROS: where the robot and each person are, who is tracked, and its script.

A person the robot has looked for (and who has not left) is tracked; navigating takes the tracked persons
along (they follow the robot); a person the script sends away leaves the tracker
and the zones, and comes back to the robot's zone ``return_after`` seconds later
(untracked until looked for again). The script makes the Nth goal of a skill fail,
never end (until it is cancelled), or send a person away when it starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

SKILLS = ("say", "navigate_to", "look_at", "look_for_human", "play_motion")


def _skill(name: str) -> str:
    if name not in SKILLS:
        raise ValueError(f"unknown skill '{name}' (skills: {', '.join(SKILLS)})")
    return name


def goal_ref(text: str) -> tuple[str, int]:
    """``play_motion#2`` -> (play_motion, 2); ``say`` -> (say, 1)."""
    skill, _, number = text.partition("#")
    if number and not number.isdigit():
        raise ValueError(f"'{text}': the goal number after # is a whole number, like say#2")
    return _skill(skill), int(number or 1)


@dataclass
class Script:
    """What the robot is told to do besides its job: durations, failures, hangs, departures."""

    duration: float = 0.2
    durations: dict[str, float] = field(default_factory=dict)
    fail: set[tuple[str, int]] = field(default_factory=set)
    hang: set[tuple[str, int]] = field(default_factory=set)
    leave: dict[tuple[str, int], str] = field(default_factory=dict)  # (skill, n) -> person
    return_after: float = 1.0

    def duration_of(self, skill: str) -> float:
        return self.durations.get(skill, self.duration)


@dataclass
class World:
    robot: str
    robot_zone: str
    persons: dict[str, str | None]  # person -> zone (None: away)
    script: Script = field(default_factory=Script)
    namespace: str = ""  # its servers and topics under /NAMESPACE
    tracked: set[str] = field(default_factory=set)
    away_since: dict[str, float] = field(default_factory=dict)
    goals: dict[str, int] = field(default_factory=dict)  # skill -> goals received so far

    def start(self, skill: str, now: float) -> tuple[int, list[str]]:
        """A goal of ``skill`` starts: its number, and what the script does now (lines to print)."""
        number = self.goals.get(skill, 0) + 1
        self.goals[skill] = number
        said = []
        person = self.script.leave.get((skill, number))
        if person is not None and self.persons.get(person) is not None:
            self.persons[person] = None
            self.tracked.discard(person)
            self.away_since[person] = now
            said.append(f"{person} left")
        return number, said

    def finish(self, skill: str, number: int, goal: dict) -> tuple[bool, str]:
        """The effect of a goal that ran its time: (succeeded, why not)."""
        if (skill, number) in self.script.fail:
            return False, f"commanded failure ({skill}#{number})"
        if skill == "navigate_to":
            self.robot_zone = str(goal.get("target", self.robot_zone))
            for person in self.tracked:
                self.persons[person] = self.robot_zone
        elif skill == "look_for_human":
            wanted = str(goal.get("person_id", ""))
            present = [p for p, zone in self.persons.items() if zone is not None]
            if wanted and wanted not in present:
                return False, f"{wanted} is not to be seen"
            self.tracked |= {wanted} if wanted else set(present)
        return True, ""

    def tick(self, now: float) -> list[str]:
        """Persons away long enough come back, to where the robot is."""
        said = []
        for person, since in list(self.away_since.items()):
            if now - since >= self.script.return_after:
                del self.away_since[person]
                self.persons[person] = self.robot_zone
                said.append(f"{person} is back in {self.robot_zone}")
        return said

    def placements(self) -> list[tuple[str, str]]:
        here = [(self.robot, self.robot_zone)]
        return here + sorted((p, zone) for p, zone in self.persons.items() if zone is not None)
