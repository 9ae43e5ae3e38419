"""An event's recovery told in the therapist's words, with the use case's own names: what the robot does
first (in the order of the recovery plan), then how the interrupted island goes on, and the step the
session takes next — "patient-left p1: the robot does search-patient p1 nao, then island exercise starts
again at exercise-ready (next: execute-pose nao p1 s1 e1)". The planner's reasons (``can-continue``,
``restore-island-2``) stay in the engineers' view beside it."""

from __future__ import annotations

from collections.abc import Sequence

from compiler.vocabulary import RESUME_NOMINAL_FLOW
from pelea_py.core.usecase import IslandSpec, UseCaseInfo

Step = tuple[str, Sequence[str]]


def told_recovery(info: UseCaseInfo, event: str, steps: Sequence[Step] | None) -> str:
    """``event`` ("patient-left p1") and the plan made after it, told as one sentence."""
    if steps is None:
        return f"{event}: no recovery was found; the session stops"
    restorers = {island.restorer: island for island in info.islands}
    first: list[str] = []
    island: IslandSpec | None = None
    resumed = False
    rest = list(steps)
    while rest:
        name, args = rest.pop(0)
        if name in restorers:
            island = restorers[name]
            break
        if name == RESUME_NOMINAL_FLOW:
            resumed = True
            break
        if name not in info.bookkeeping:
            first.append(" ".join([name, *args]))
    upcoming = next((" ".join([n, *a]) for n, a in rest if n not in info.bookkeeping and n != RESUME_NOMINAL_FLOW), "")
    doing = f"the robot does {', then '.join(first)}" if first else "the robot does nothing first"
    sentence = f"{event}: {doing}, then {goes_on(island, resumed)}"
    return sentence + (f" (next: {upcoming})" if upcoming else "")


def bookkeeping_in_words(info: UseCaseInfo) -> dict[str, str]:
    """The architecture's own plan steps in words, by name (each island's restorer, the resume): how a
    plan shown to the therapist says them, with the same words as :func:`told_recovery`."""
    words = {island.restorer: goes_on(island, False) for island in info.islands if island.restorer}
    return {**words, RESUME_NOMINAL_FLOW: "back to the flow"}


def goes_on(island: IslandSpec | None, resumed: bool) -> str:
    """How the session goes on after a recovery: the island restored (restarted or resumed), or the flow."""
    if island is None:
        return "the session goes on where it stopped" if resumed else "the session goes on"
    at = f" at {island.restoration_point}" if island.restoration_point else ""
    kept = island.after_an_event.removeprefix("resumes").strip()
    if not island.after_an_event.startswith("resumes") or not kept:
        return f"island {island.name} starts again{at}"
    names = [k.strip() for k in kept.split(",")]
    listed = names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"
    return f"island {island.name} goes on{at}, with {listed} as they were"
