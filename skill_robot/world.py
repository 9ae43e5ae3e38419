"""The skill robot's world without ROS: where the robot and each person are, who is tracked, and its script.

A person the robot has looked for (and who has not left) is tracked; navigating takes the tracked persons
along (they follow the robot); a person the script sends away leaves the tracker
and the zones, and comes back to the robot's zone ``return_after`` seconds later
(untracked until looked for again). A table may hold blocks: ``manipulate`` picks one
up or places the one held — done by the robot itself, or by a person the robot asks
(who does it when the goal has run its time), each only where the blocks allow it.
The script makes the Nth goal of a skill fail, never end (until it is cancelled),
send a person away, or knock a block over (it and all above it fall to the table)
when it starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

SKILLS = ("say", "navigate_to", "look_at", "look_for_human", "play_motion", "manipulate")
TABLE = "table"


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
    topple: dict[tuple[str, int], str] = field(default_factory=dict)  # (skill, n) -> block knocked over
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
    blocks: dict[str, str] = field(default_factory=dict)  # block -> what it rests on: table, a block, or a hand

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
        block = self.script.topple.get((skill, number))
        if block is not None and block in self.blocks:
            said.append(f"{block} was knocked over: {', '.join(self.knock_over(block))} on the table")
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
        elif skill == "manipulate":
            return self.manipulate(str(goal.get("agent", "")), str(goal.get("verb", "")), str(goal.get("object", "")),
                                   str(goal.get("target", "")))
        return True, ""

    # -- the table ---------------------------------------------------------------------------
    @property
    def hands(self) -> list[str]:
        """Who can hold a block: the robot and every person at the table (not away)."""
        return [self.robot] + sorted(p for p, zone in self.persons.items() if zone is not None)

    def is_clear(self, block: str) -> bool:
        return self.blocks.get(block) not in self.hands and block not in self.blocks.values()

    def holding(self, agent: str) -> str | None:
        return next((b for b, under in self.blocks.items() if under == agent), None)

    def manipulate(self, agent: str, verb: str, block: str, target: str) -> tuple[bool, str]:
        """A pick or a place by ``agent``, if the table allows it: (done, why not)."""
        if agent not in self.hands:
            return False, f"{agent or 'nobody'} is not at the table"
        if block not in self.blocks:
            return False, f"there is no block {block!r} on the table"
        if verb == "pick":
            if self.holding(agent) is not None:
                return False, f"{agent} already holds {self.holding(agent)}"
            if not self.is_clear(block):
                return False, f"{block} is not free to pick up"
            self.blocks[block] = agent
            return True, ""
        if verb == "place":
            if self.blocks[block] != agent:
                return False, f"{agent} does not hold {block}"
            if target != TABLE and (target not in self.blocks or target == block or not self.is_clear(target)):
                return False, f"{block} cannot go on {target or 'nothing'}"
            self.blocks[block] = target
            return True, ""
        return False, f"unknown verb {verb!r} (pick or place)"

    def knock_over(self, block: str) -> list[str]:
        """``block`` and every block above it fall onto the table (out of a hand too): those that fell."""
        fallen = [block]
        while (above := next((b for b, under in self.blocks.items() if under == fallen[-1]), None)) is not None:
            fallen.append(above)
        for each in fallen:
            self.blocks[each] = TABLE
        return fallen

    def scene(self) -> dict[str, list]:
        """The table as a perception pipeline reports it (the fields of ``pelea_skills/msg/TableScene``)."""
        hands = self.hands
        return {"on_table": sorted(b for b, under in self.blocks.items() if under == TABLE),
                "stacked": sorted((b, under) for b, under in self.blocks.items() if under in self.blocks),
                "held": sorted((b, under) for b, under in self.blocks.items() if under in hands),
                "clear": sorted(b for b in self.blocks if self.is_clear(b)),
                "free_hands": [h for h in hands if self.holding(h) is None]}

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
