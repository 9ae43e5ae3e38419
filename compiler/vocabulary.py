"""The names the paper's formalization gives the architecture's own facts, fluent and actions.

The compiler declares them in every domain it writes (section 5: the nominal flow
runs while ``(can-continue)`` holds; a restorer per island; the resume before any
island), and the architecture reads them back: monitoring removes
``(can-continue)`` on an exogenous event, reports tell bookkeeping from the
robot's actions. One spelling, here, for both.
"""

from __future__ import annotations

#: The nominal flow goes on while this holds; an exogenous event removes it.
CAN_CONTINUE = "can-continue"
#: A restorer has run: the island's restoration point may be left again.
RESTORE = "restore"
#: A corrective action has run: the island's restorer may run.
RESTORE_ACTION = "restore-action"
#: The island the session is in (0: none yet).
ISLAND_NUMBER = "island-number"
#: Recovery before any island was entered: nothing to undo, the flow resumes where it stopped.
RESUME_NOMINAL_FLOW = "resume-nominal-flow"
#: Each island's restorer is named this, then the island's number.
RESTORER_PREFIX = "restore-island-"


def restorer_name(number: int) -> str:
    """The restorer of island ``number``: stable, so that plans and tests can refer to it."""
    return f"{RESTORER_PREFIX}{number}"


def is_bookkeeping(action: str) -> bool:
    """Whether an action is the architecture's own (a restorer, the resume), not the robot's."""
    return action.startswith(RESTORER_PREFIX) or action == RESUME_NOMINAL_FLOW
