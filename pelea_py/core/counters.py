"""A classical target's counters that have run out: the first thing a no-plan answer names.

The classical target writes a counter's values as objects ``n0 … nK`` chained by
``(next ?n ?m)`` facts, with room beyond the model's own numbers for what recoveries
add (``compiler.classical.RECOVERY_HEADROOM``). A counter fact at the value with no
next one can never be increased again: a plan that needs it does not exist, and the
planner's own account of why (needs, circles) would hide the reason.
"""

from __future__ import annotations

from pelea_py.core.state import WorldState, atom_text


def exhausted_counters(state: WorldState) -> list[str]:
    """``(rounds) at n13`` for each counter fact at the last value the state's ``next`` facts give."""
    successors = {fact[1] for fact in state.facts if fact[0] == "next" and len(fact) == 3}
    if not successors:
        return []
    values = successors | {fact[2] for fact in state.facts if fact[0] == "next" and len(fact) == 3}
    last = values - successors
    return [f"{atom_text(fact[:-1])} at {fact[-1]}" for fact in sorted(state.facts)
            if fact[0] not in ("next", "less") and len(fact) >= 2 and fact[-1] in last]


def ran_out(state: WorldState) -> str:
    """The no-plan explanation's first words when a counter has run out, else ""."""
    found = exhausted_counters(state)
    if not found:
        return ""
    return (f"the counter {', '.join(found)} has run out: the classical target counts only that far, each "
            "recovery that repeats a counted step adds one (--target numeric has no such limit)")
