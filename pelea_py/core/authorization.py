"""Which dispatch monitoring's status authorizes: the one rule execution and the robot both apply.

Monitoring is the session's authority: its status names a plan and the index of
the step to perform next, and only while the session is executing. Execution
dispatches that step, and the robot performs a command only if it is that step
(defence in depth behind the messages' seals); both read the authorization here.
"""

from __future__ import annotations

from collections.abc import Mapping

from pelea_py.core.codec import MessageError
from pelea_py.core.payloads import Plan, Status, Step, dispatch_id, dispatch_parts


def authorized_step(status: Status | None, plans: Mapping[int, Plan]) -> tuple[str, int, Step] | None:
    """(dispatch id, step index, step) that ``status`` authorizes, or None: none now (not executing,
    a plan not received yet, or an index past its end)."""
    if status is None or status.phase != "executing":
        return None
    plan = plans.get(status.plan_id)
    if plan is None or status.next_index >= len(plan.steps):
        return None
    return dispatch_id(plan.plan_id, status.next_index), status.next_index, plan.steps[status.next_index]


def comes_after(ident: str, authorized: str) -> bool:
    """Whether dispatch ``ident`` comes after ``authorized`` (a later plan, or later in the same plan):
    its authorization may still be on its way."""
    try:
        return dispatch_parts(ident) > dispatch_parts(authorized)
    except MessageError:
        return False
