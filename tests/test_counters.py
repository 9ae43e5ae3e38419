"""The classical target's counters: room for what recoveries add, and a no-plan that names one run out."""

from __future__ import annotations

from pathlib import Path

from compiler import compile_file
from compiler.classical import RECOVERY_HEADROOM
from pelea_py.core.decision_support import DecisionSupportDecisions
from pelea_py.core.payloads import ReplanRequest, snapshot_of
from pelea_py.core.state import WorldState
from pelea_py.ports.planner import PlanOutcome

MODELS = Path(__file__).resolve().parent / "models"


def test_the_classical_problem_counts_beyond_the_models_largest_number():
    """mini's bound is 2 waves: a recovery that repeats a wave in the last round still has a next value."""
    problem = compile_file(MODELS / "mini.xml", target="classical").files["problem.pddl"]
    last = 2 + RECOVERY_HEADROOM
    assert f"(next n{last - 1} n{last})" in problem
    assert f"(next n{last} " not in problem


class NoPlan:
    def plan(self, state):
        return PlanOutcome(None, "kairos", 0.01, "unsolvable_proven", "(done ann) can never be reached: a circle")


def request_in(facts: set[tuple[str, ...]]) -> ReplanRequest:
    return ReplanRequest(1, "test", snapshot_of(WorldState(frozenset(facts))))


def chain(last: int) -> set[tuple[str, ...]]:
    return {("next", f"n{v}", f"n{v + 1}") for v in range(last)}


def test_a_no_plan_names_the_counter_that_ran_out_before_the_planners_account():
    decisions = DecisionSupportDecisions(NoPlan())
    [out] = decisions.on_request(request_in(chain(12) | {("waves", "ann", "n12"), ("seen", "robbie", "ann")}))
    message = out.payload.message
    assert message.startswith("no plan: the counter (waves ann) at n12 has run out"), message
    assert message.endswith("(done ann) can never be reached: a circle")


def test_a_counter_with_values_left_is_not_said_to_have_run_out():
    decisions = DecisionSupportDecisions(NoPlan())
    [out] = decisions.on_request(request_in(chain(12) | {("waves", "ann", "n3")}))
    assert out.payload.message == "no plan: (done ann) can never be reached: a circle"
