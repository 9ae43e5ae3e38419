"""Decision support's decisions, driven without DDS, planning for real through the planner chain."""

from __future__ import annotations

from pelea_py.core import topics
from pelea_py.core.decision_support import KEPT_PLANS, DecisionSupportDecisions
from pelea_py.core.payloads import ReplanRequest, snapshot_of
from pelea_py.core.state import WorldState
from pelea_py.planners.chain import PlannerChain
from pelea_py.ports.planner import PlanOutcome


def _chain(compiled_dir):
    out = compiled_dir("rehabilitation")
    return PlannerChain(out / "domain.pddl", out / "problem.pddl")


def test_a_request_is_planned_and_its_plan_kept_before_it_is_sent(compiled_dir):
    chain = _chain(compiled_dir)
    told: list[str] = []
    decisions = DecisionSupportDecisions(chain, log=told.append)
    request = ReplanRequest(1, "initial plan", snapshot_of(chain.task.initial_state()))
    (answer,) = decisions.on_request(request)
    plan = answer.payload
    assert answer.topic == topics.PLAN and not answer.again
    assert (plan.plan_id, plan.request_id, plan.status, plan.engine) == (1, 1, "solved", "kairos")
    assert chain.task.reaches_goals(chain.task.initial_state(), plan.steps)
    changes, dropped = decisions.memory_changes()
    assert list(changes) == ["answered 1"] and dropped == []
    assert decisions.memory_changes() == ({}, [])  # kept once
    assert told[0].startswith(f"plan 1: solved, {len(plan.steps)} steps by kairos in ")


def test_a_request_asked_again_gets_the_same_plan_never_a_new_one(compiled_dir):
    chain = _chain(compiled_dir)
    decisions = DecisionSupportDecisions(chain)
    first = decisions.on_request(ReplanRequest(3, "initial plan", snapshot_of(chain.task.initial_state())))[0]
    decisions.memory_changes()
    other_state = snapshot_of(WorldState(frozenset(), {}))  # even with another state: the answer stands
    (again,) = decisions.on_request(ReplanRequest(3, "initial plan", other_state))
    assert again.again and again.payload == first.payload
    assert decisions.memory_changes() == ({}, [])


def test_a_restarted_decision_support_sends_its_latest_plan_again(compiled_dir):
    chain = _chain(compiled_dir)
    before = DecisionSupportDecisions(chain)
    for number in (1, 2):
        before.on_request(ReplanRequest(number, "r", snapshot_of(chain.task.initial_state())))
    memory, _ = before.memory_changes()
    after = DecisionSupportDecisions(chain)
    (latest,) = after.resume(memory)
    assert latest.again and latest.payload == before.answered[2]
    assert after.on_request(ReplanRequest(1, "r", snapshot_of(chain.task.initial_state())))[0].payload == before.answered[1]


def test_only_the_last_answers_are_kept():
    class Instant:
        name = "instant"

        def plan(self, state):
            return PlanOutcome((), "instant", 0.0, "solved")

        def release(self):
            pass

    decisions = DecisionSupportDecisions(Instant())
    empty = snapshot_of(WorldState(frozenset(), {}))
    for number in range(1, KEPT_PLANS + 3):
        decisions.on_request(ReplanRequest(number, "r", empty))
    changes, dropped = decisions.memory_changes()
    assert len(changes) == KEPT_PLANS + 2 and dropped == ["answered 1", "answered 2"]
    assert sorted(decisions.answered) == list(range(3, KEPT_PLANS + 3))


def test_no_plan_and_a_crashing_planner_are_answers_not_the_end():
    class Broken:
        name = "broken"

        def plan(self, state):
            raise RuntimeError("segfault in the search")

        def release(self):
            pass

    class Proven:
        name = "proven"

        def plan(self, state):
            return PlanOutcome(None, "proven", 0.01, "unsolvable_proven", "the goal needs (greeted p1)")

        def release(self):
            pass

    empty = snapshot_of(WorldState(frozenset(), {}))
    (crashed,) = DecisionSupportDecisions(Broken(), engine="broken").on_request(ReplanRequest(1, "r", empty))
    assert (crashed.payload.status, crashed.payload.message) == ("error", "planner failed: segfault in the search")
    (none,) = DecisionSupportDecisions(Proven()).on_request(ReplanRequest(1, "r", empty))
    assert (none.payload.status, none.payload.message) == ("no-plan", "no plan: the goal needs (greeted p1)")
