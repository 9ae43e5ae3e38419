"""Every topic of a session in one table: its name, the payload it carries and how it is delivered.

The architecture's wiring (who publishes and who reads what) is this table plus
the decisions classes that name its constants. A topic is named as the session
sees it (``/pelea/plan``: in traces, seals and on the command line); the ROS
ring creates it *relative* to the node's namespace (:func:`ros_name`), so a
namespace given to a session's nodes moves every one of its topics with it.
How each delivery is made in DDS (QoS) is the ring's business
(:mod:`pelea_py.ros.qos`); what a late reader must get is decided here.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from pelea_py.core.payloads import (
    ActionDispatch,
    ActionResult,
    ExpectedState,
    Plan,
    ReplanRequest,
    RobotCommand,
    RobotEvent,
    RobotFeedback,
    SensorReadings,
    StateSnapshot,
    Status,
)


class Delivery(str, Enum):
    """What a reader that starts late (or restarts) gets of a topic."""

    #: State, not events: the latest one (the plan, the status, the pending request).
    LATEST = "latest"
    #: Actions and their outcomes: the last few, so a restarted reader gets the action in flight
    #: again (its dispatch id makes it done at most once) and a reader slowed down by a flood still
    #: gets every one (with only the latest kept, a newer dispatch replaced one not yet read).
    RECENT = "recent"
    #: News: nothing sent before it started (one such message is a replay).
    NEWS = "news"


@dataclass(frozen=True)
class Topic:
    name: str
    payload: type
    delivery: Delivery


REPLAN_REQUEST = "/pelea/replan_request"
PLAN = "/pelea/plan"
STATUS = "/pelea/status"
ACTION_DISPATCH = "/pelea/action_dispatch"
ACTION_RESULT = "/pelea/action_result"
STATE = "/pelea/state"
EXPECTED_STATE = "/pelea/expected_state"
ROBOT_COMMAND = "/robot/command"
ROBOT_SENSORS = "/robot/sensors"
ROBOT_FEEDBACK = "/robot/feedback"
ROBOT_EVENTS = "/robot/events"
#: Between the two sides of a split run (robot on its own host): each side's launcher says it is alive.
#: Not a session topic: no node reads it and the trace does not keep it (:mod:`pelea_py.core.link`).
HEARTBEAT = "/pelea/heartbeat"

#: The session's topics (monitoring reads results and states, asks for plans, announces the status;
#: execution dispatches; highToLow commands the robot; lowToHigh reports what it senses and did).
TABLE: dict[str, Topic] = {topic.name: topic for topic in (
    Topic(REPLAN_REQUEST, ReplanRequest, Delivery.LATEST),  # monitoring -> decision support
    Topic(PLAN, Plan, Delivery.LATEST),  # decision support -> monitoring, execution, robot
    Topic(STATUS, Status, Delivery.LATEST),  # monitoring -> execution, robot: what is authorized
    Topic(ACTION_DISPATCH, ActionDispatch, Delivery.RECENT),  # execution -> highToLow
    Topic(ACTION_RESULT, ActionResult, Delivery.RECENT),  # lowToHigh, execution, highToLow -> monitoring
    Topic(STATE, StateSnapshot, Delivery.NEWS),  # lowToHigh -> monitoring
    Topic(EXPECTED_STATE, ExpectedState, Delivery.NEWS),  # monitoring -> anyone watching
    Topic(ROBOT_COMMAND, RobotCommand, Delivery.RECENT),  # highToLow -> robot
    Topic(ROBOT_SENSORS, SensorReadings, Delivery.NEWS),  # robot -> lowToHigh
    Topic(ROBOT_FEEDBACK, RobotFeedback, Delivery.RECENT),  # robot -> lowToHigh
    Topic(ROBOT_EVENTS, RobotEvent, Delivery.NEWS),  # pelea inject, the editor -> simulated robot
)}

#: Topic name -> payload type.
TOPICS: dict[str, type] = {name: topic.payload for name, topic in TABLE.items()}
LATCHED_TOPICS = frozenset(n for n, t in TABLE.items() if t.delivery is Delivery.LATEST)
REDELIVERED_TOPICS = frozenset(n for n, t in TABLE.items() if t.delivery is Delivery.RECENT)
#: Topics whose writers hand a new reader what they kept (a restarted reader gets it again).
KEPT_TOPICS = LATCHED_TOPICS | REDELIVERED_TOPICS


def ros_name(topic: str) -> str:
    """The name a node creates ``topic`` under: relative, so that the node's namespace applies."""
    return topic.lstrip("/")
