"""A message sent but not acted on: which node of the session has stopped hearing, and on which topic.

A node can be alive and discovered yet deaf — its transport port broken under
load, its process stopped, a callback stuck — and the session then waits without
a word: monitoring asks for a plan again every second, decision support answers
each time, nothing moves. Each hop of the architecture has a visible answer,
so the session's trace tells a deaf node from a slow one:

- a solved plan → monitoring's status adopts it (or asks for another);
- a status that authorizes a step → execution dispatches it;
- a dispatch → highToLow commands the robot or acknowledges the step;
- the result of the authorized step → monitoring's status moves on.

A cause not answered within :data:`STALL_AFTER` seconds names the node and the
topic it did not act on. Only hops whose answer is immediate are watched: an
action that takes long, or a planner that plans long, has its own time-out. Only
causes from the node whose role it is to send them count (a plan from decision
support that answers one of monitoring's requests, a status from monitoring, a
dispatch from execution): a message that the nodes rightly ignore owes nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from pelea_py.core import topics

#: Seconds a cause may wait for its answer before the node that owes it counts as deaf (a flood on
#: every topic delays a hop by up to ~5 s: slow, not deaf).
STALL_AFTER = 8.0
#: Seconds a restarted node has to start and catch up (reading its task, matching its topics) before
#: what it owes is timed: on a busy machine a start takes several seconds.
RESTART_GRACE = 20.0


@dataclass(frozen=True)
class Stall:
    node: str  # the node that did not act
    topic: str  # on what it did not act
    what: str  # the cause, in words

    def line(self, waited: float) -> str:
        return f"{self.node} has not acted on {self.what} (on {self.topic}) for {waited:.1f} s"


@dataclass
class _Pending:
    stall: Stall
    since: float
    answered: Callable[[str, dict], bool]  # (topic, body) -> whether this message answers the cause


@dataclass
class StallWatch:
    """This session's messages in (topic, body, time); the hop left unanswered too long out."""

    stall_after: float = STALL_AFTER
    pending: dict[tuple, _Pending] = field(default_factory=dict)
    steps: dict[int, int] = field(default_factory=dict)  # plan id -> its number of steps
    status: tuple[str, int, int] | None = None  # monitoring's last (phase, plan id, next index)
    excused: dict[str, float] = field(default_factory=dict)  # node -> until when it is starting again
    requests: set[int] = field(default_factory=set)  # the plan requests monitoring sent
    # Answers heard before their cause (each topic has its own reader: under load a dispatch can come in
    # before the status that authorized it): a cause already answered owes nothing.
    dispatched: set[str] = field(default_factory=set)  # dispatch ids execution sent
    taken: set[str] = field(default_factory=set)  # dispatch ids the robot was commanded for

    def heard(self, topic: str, body: dict, now: float, sender: str = "") -> None:
        """One of the session's messages (``sender``: its envelope's sender, ``node.id``)."""
        for key in [k for k, p in self.pending.items() if p.answered(topic, body)]:
            del self.pending[key]
        role = sender.split(".", 1)[0]
        if topic == topics.ACTION_DISPATCH and role == "execution":
            self.dispatched.add(str(body["dispatch_id"]))
        elif topic == topics.ROBOT_COMMAND or topic == topics.ACTION_RESULT and body.get("status") != "timeout":
            self.taken.add(str(body.get("dispatch_id")))
        if topic == topics.REPLAN_REQUEST and role == "monitoring":
            self.requests.add(int(body["request_id"]))
        cause = _CAUSES.get(topic)
        if cause is not None and role in cause[0]:
            cause[1](self, body, now)

    def check(self, now: float) -> tuple[Stall, float] | None:
        """The oldest cause left unanswered for longer than :attr:`stall_after` (and how long), if any."""
        late = [p for p in self.pending.values() if now - p.since >= self.stall_after]
        if not late:
            return None
        oldest = min(late, key=lambda p: p.since)
        return oldest.stall, now - oldest.since

    def restarted(self, node: str, now: float) -> None:
        """The node starts again: what it owed is asked of it again by the session itself, and what it
        will owe is timed once it has had :data:`RESTART_GRACE` seconds to start."""
        self.pending = {k: p for k, p in self.pending.items() if p.stall.node != node}
        self.excused[node] = now + RESTART_GRACE

    def _expect(self, key: tuple, stall: Stall, now: float, answered: Callable[[str, dict], bool]) -> None:
        if key not in self.pending:  # a cause sent again keeps its first time
            self.pending[key] = _Pending(stall, max(now, self.excused.get(stall.node, now)), answered)

    def _plan(self, plan: dict, now: float) -> None:
        if plan.get("status") != "solved":
            return
        ident, request = int(plan["plan_id"]), int(plan["request_id"])
        if request not in self.requests:
            return  # no request of monitoring's: nothing it must adopt
        self.steps[ident] = len(plan.get("steps", []))
        if self.status is not None and (self.status[1] >= ident or self.status[0] == "finished"):
            return  # adopted before the plan was heard here (its status came first)

        def adopted(topic: str, body: dict) -> bool:
            return (topic == topics.STATUS and (body["plan_id"] >= ident or body["phase"] == "finished")) or \
                (topic == topics.REPLAN_REQUEST and body["request_id"] > request)

        self._expect(("plan", ident), Stall("monitoring", topics.PLAN, f"plan {ident}"), now, adopted)

    def _status(self, status: dict, now: float) -> None:
        phase, plan, index = status["phase"], int(status["plan_id"]), int(status["next_index"])
        self.status = (phase, plan, index)
        if phase != "executing" or index >= self.steps.get(plan, 0):
            return
        ident = f"{plan}:{index}"
        if ident in self.dispatched:
            return  # its dispatch was heard first

        def dispatched(topic: str, body: dict) -> bool:
            if topic == topics.STATUS:  # authorized no more (an event, a replan)
                return (body["phase"], body["plan_id"], body["next_index"]) != ("executing", plan, index)
            return topic == topics.ACTION_DISPATCH and body["dispatch_id"] == ident

        self._expect(("authorized", ident), Stall("execution", topics.STATUS, f"the authorization of step {ident}"),
                     now, dispatched)

    def _dispatch(self, dispatch: dict, now: float) -> None:
        ident = dispatch["dispatch_id"]
        if str(ident) in self.taken:
            return  # the robot's command (or the step's result) was heard first

        def taken(topic: str, body: dict) -> bool:  # execution's time-out result says nobody took it
            return topic == topics.ROBOT_COMMAND and body["dispatch_id"] == ident or \
                topic == topics.ACTION_RESULT and body["dispatch_id"] == ident and body.get("status") != "timeout"

        self._expect(("dispatch", ident), Stall("high_to_low", topics.ACTION_DISPATCH, f"dispatch {ident}"), now, taken)

    def _result(self, result: dict, now: float) -> None:
        plan, index = int(result["plan_id"]), int(result["index"])
        if self.status is None or self.status != ("executing", plan, index):
            return  # not the step monitoring waits for (a late result, an earlier plan's)

        def moved_on(topic: str, body: dict) -> bool:
            return topic == topics.REPLAN_REQUEST or topic == topics.STATUS and \
                (body["phase"], body["plan_id"], body["next_index"]) != ("executing", plan, index)

        self._expect(("result", plan, index), Stall("monitoring", topics.ACTION_RESULT, f"the result of step {plan}:{index}"),
                     now, moved_on)


#: Topic -> (the roles whose message on it is a cause, what it makes someone owe).
_CAUSES: dict[str, tuple[frozenset[str], Callable[[StallWatch, dict, float], None]]] = {
    topics.PLAN: (frozenset({"decision_support"}), StallWatch._plan),
    topics.STATUS: (frozenset({"monitoring"}), StallWatch._status),
    topics.ACTION_DISPATCH: (frozenset({"execution"}), StallWatch._dispatch),
    topics.ACTION_RESULT: (frozenset({"low_to_high", "high_to_low", "execution"}), StallWatch._result),
}
