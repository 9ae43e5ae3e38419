"""``--inject-after``: an exogenous event published right after a chosen dispatch, for demos and tests.

The target is an action name, optionally with its arguments and the occurrence
to aim at: ``lead-activity``, ``"lead-activity ana nao dance"``,
``"lead-activity ana nao dance#2"`` (the second time that step is dispatched).
A target that is not an action of the domain is refused before anything
starts; one that no step of the first plan matches ends the session before its
first action; one that never fired is reported at the end. A test of an event
never silently tests nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

from compiler.errors import did_you_mean
from pelea_py.core.payloads import RobotEvent
from pelea_py.core.usecase import UnknownEventError, UseCaseInfo


@dataclass(frozen=True)
class StepPattern:
    """Which dispatch to inject after: a name, maybe the arguments, and the occurrence (1: the first)."""

    name: str
    args: tuple[str, ...] | None = None
    occurrence: int = 1

    @classmethod
    def parse(cls, text: str) -> StepPattern:
        body, hash_, count = text.strip().rpartition("#") if "#" in text else (text.strip(), "", "")
        if hash_ and not (count.isdigit() and int(count) >= 1):
            raise ValueError(f"--inject-after '{text}': after '#' comes the occurrence, a whole number from 1")
        words = body.split()
        if not words:
            raise ValueError(f"--inject-after '{text}': give an action, like 'correct-pose' or 'correct-pose nao e1 p1#2'")
        return cls(words[0], tuple(words[1:]) or None, int(count) if hash_ else 1)

    def matches(self, name: str, args: list[str]) -> bool:
        return name == self.name and (self.args is None or tuple(args) == self.args)

    def text(self) -> str:
        step = " ".join([self.name, *(self.args or ())])
        return f"{step}#{self.occurrence}" if self.occurrence != 1 else step


@dataclass(frozen=True)
class Injection:
    """Inject ``event`` right after the dispatch ``after`` aims at."""

    after: StepPattern
    event: RobotEvent


def parse_injections(pairs: list[list[str]]) -> list[Injection]:
    injections = []
    for target, event in pairs:
        words = event.split()
        if not words:
            raise ValueError(f'--inject-after takes ACTION "EVENT ARGS...", got {target!r} {event!r}')
        injections.append(Injection(StepPattern.parse(target), RobotEvent(words[0], words[1:])))
    return injections


def check_injections(injections: list[Injection], info: UseCaseInfo, objects: dict[str, list[str]],
                     actions: dict[str, int] | None = None) -> None:
    """The same checks as ``pelea inject`` for each event, and its target an action of the domain.

    ``actions``: each action's number of parameters (None: not known, so not checked).
    """
    for injection in injections:
        target = injection.after
        where = f"pelea run: --inject-after {target.text()}"
        if actions is not None and target.name not in actions:
            raise ValueError(f"{where}: '{target.name}' is not an action of the domain"
                             f"{did_you_mean(target.name, actions)} (actions: {', '.join(sorted(actions))})")
        if actions is not None and target.args is not None and len(target.args) != actions[target.name]:
            raise ValueError(f"{where}: '{target.name}' takes {actions[target.name]} argument(s), got "
                             f"{len(target.args)}")
        try:
            info.event(injection.event.name).check_objects(injection.event.args, objects)
        except UnknownEventError as error:
            raise ValueError(f"{where}: {error}") from None


class Injector:
    """Follows the dispatches and says which events are due; the observer publishes them.

    Arguments are matched as the robot is given them (the classical target's counter values are
    left out), so one target means the same step for both targets.
    """

    def __init__(self, injections: list[Injection], info: UseCaseInfo | None = None) -> None:
        self.pending = list(injections)
        self.info = info
        self.seen = [0] * len(self.pending)  # matching dispatches so far, per pending injection

    def _args(self, name: str, args: list[str]) -> list[str]:
        return self.info.robot_args(name, args) if self.info else list(args)

    def unmatched_by(self, steps: list[tuple[str, list[str]]]) -> list[Injection]:
        """The pending injections that no step of ``steps`` (the first plan) matches."""
        return [i for i in self.pending if not any(i.after.matches(n, self._args(n, a)) for n, a in steps)]

    def dispatched(self, name: str, args: list[str]) -> list[RobotEvent]:
        """The events due right after this dispatch (each dispatch id is passed once)."""
        due, pending, seen = [], [], []
        for injection, count in zip(self.pending, self.seen):
            if injection.after.matches(name, self._args(name, args)):
                count += 1
            if count == injection.after.occurrence:
                due.append(injection.event)
            else:
                pending.append(injection)
                seen.append(count)
        self.pending, self.seen = pending, seen
        return due
