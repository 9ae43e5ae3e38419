"""Every payload the nodes exchange, as a typed frozen dataclass, and how dispatches are named.

The payloads are the architecture's vocabulary — a replan request, a plan, monitoring's
status, a dispatch and its result, the robot's commands, readings and feedback —
independent of how they travel (:mod:`pelea_py.ros.envelope` seals them in
``std_msgs/String``) and of who decides them (the decisions classes of
:mod:`pelea_py.core`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from pelea_py.core.codec import OMITTED_AT_DEFAULT, MessageError
from pelea_py.core.state import GroundAtom, WorldState


@dataclass(frozen=True)
class Step:
    """One ground action of a plan: ``greet-patient nao p1``. The one plan-step type of the project —
    planners, monitoring, messages — it unpacks as ``name, args = step``."""

    name: str
    args: list[str]

    def text(self) -> str:
        return f"({' '.join([self.name, *self.args])})"

    def __iter__(self) -> Iterator[Any]:
        return iter((self.name, self.args))


@dataclass(frozen=True)
class FluentValue:
    fluent: list[str]
    value: float


@dataclass(frozen=True)
class StateSnapshot:
    """True ground atoms (everything else false) and numeric values."""

    facts: list[list[str]] = field(default_factory=list)
    values: list[FluentValue] = field(default_factory=list)


@dataclass(frozen=True)
class ReplanRequest:
    """Monitoring asks decision support for a plan from ``state``."""

    request_id: int
    reason: str
    state: StateSnapshot


@dataclass(frozen=True)
class Plan:
    """Decision support's answer; ``steps`` is empty when no plan exists."""

    plan_id: int
    request_id: int
    status: str  # "solved" | "no-plan" | "error"
    steps: list[Step]
    engine: str
    planning_seconds: float
    message: str = ""


@dataclass(frozen=True)
class Status:
    """Monitoring's word on the session; execution dispatches what it authorizes."""

    phase: str  # "starting" | "planning" | "executing" | "finished"
    plan_id: int
    next_index: int
    replans: int
    outcome: str = ""  # "goal-reached" | "no-plan" | "gave-up" | "rejected" when finished
    message: str = ""


@dataclass(frozen=True)
class ActionDispatch:
    """Execution sends one plan action towards the robot."""

    dispatch_id: str
    plan_id: int
    index: int
    step: Step


@dataclass(frozen=True)
class ActionResult:
    """How a dispatched action ended, with what the sensors saw right after it."""

    dispatch_id: str
    plan_id: int
    index: int
    step: Step
    status: str  # "succeeded" | "failed" | "timeout" | "rejected" (fails the same way every time)
    message: str = ""
    sensed: StateSnapshot | None = None


@dataclass(frozen=True)
class ExpectedState:
    """What monitoring predicts after the next action, for introspection."""

    plan_id: int
    index: int
    facts: list[list[str]]


@dataclass(frozen=True)
class Command:
    """One low-level command; ``robot``: which robot performs it, when a use case has several (else "")."""

    command: str
    args: list[str]
    robot: str = field(default="", metadata={OMITTED_AT_DEFAULT: True})


@dataclass(frozen=True)
class RobotCommand:
    """highToLow's translation of one action: low-level commands run in order."""

    dispatch_id: str
    step: Step
    commands: list[Command]


@dataclass(frozen=True)
class Reading:
    """One sensor reading: ``person-tracker/detected nao p1``."""

    reading: str
    args: list[str]


@dataclass(frozen=True)
class SensorReadings:
    """Everything the robot's sensors report now (a reading not listed is false)."""

    readings: list[Reading]


@dataclass(frozen=True)
class RobotFeedback:
    """The robot's report on a command batch, with its sensor readings at the end."""

    dispatch_id: str
    step: Step
    status: str  # "succeeded" | "failed"
    message: str
    readings: list[Reading]


@dataclass(frozen=True)
class Outcome:
    """How a step's commands ended on the robot: ``succeeded`` or ``failed``, with the robot's own words
    (what a robot driver says, and what the robot's feedback carries)."""

    status: str
    message: str


@dataclass(frozen=True)
class Heartbeat:
    """One side of a split run is alive: ``server`` or ``robot`` (see :mod:`pelea_py.core.link`)."""

    side: str


@dataclass(frozen=True)
class RobotEvent:
    """An exogenous event for the simulated robot: ``patient-left p1``."""

    name: str
    args: list[str]



def dispatch_id(plan_id: int, index: int) -> str:
    """The id of step ``index`` of plan ``plan_id``: deterministic, so a re-sent authorization never
    performs an action twice."""
    return f"{plan_id}:{index}"


def dispatch_parts(ident: str) -> tuple[int, int]:
    """(plan id, step index) of a dispatch id; :class:`MessageError` if it is not one."""
    plan, colon, index = ident.partition(":")
    if not (colon and plan.isdigit() and index.isdigit()):
        raise MessageError(f"'{ident}' is not a dispatch id (PLAN:STEP)")
    return int(plan), int(index)


def snapshot_of(state: WorldState) -> StateSnapshot:
    return StateSnapshot(
        facts=[list(atom) for atom in sorted(state.facts)],
        values=[FluentValue(list(key), value) for key, value in sorted(state.values.items())],
    )


def state_of(snapshot: StateSnapshot) -> WorldState:
    facts: frozenset[GroundAtom] = frozenset(tuple(f) for f in snapshot.facts if f)
    return WorldState(facts, {tuple(v.fluent): v.value for v in snapshot.values if v.fluent})
