"""Whether the other side of the robot's link is still there, for a run split over two hosts.

When the robot side (robot, highToLow, lowToHigh) runs on the robot's computer and
the rest on a server, each side's launcher sends a heartbeat every
:data:`BEAT_EVERY` seconds and watches the other's. A short loss (a Wi-Fi hand-over)
is survived: it is said once when the other side falls silent and once when it is
heard again, while DDS's reliable delivery catches up. A loss longer than the give-up
time ends the session on both sides, each with one line: the server with an
outcome, the robot stopped (its launcher stops the robot-side nodes).

Before the other side has been heard once, nothing is lost: the run's own time-out
covers a side that never comes.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Seconds between two heartbeats of a side.
BEAT_EVERY = 0.5
#: Seconds of silence after which the link is said to be lost (a few heartbeats missed).
LOST_AFTER = 2.0
#: Seconds of silence after which a side gives the session up.
GIVE_UP_AFTER = 15.0


@dataclass
class LinkWatch:
    """The other side's heartbeats, in: what to say and whether to give up, out (times in seconds)."""

    other: str  # "the robot side" / "the server side", as the lines say it
    lost_after: float = LOST_AFTER
    give_up_after: float = GIVE_UP_AFTER
    last_heard: float | None = None
    lost_since: float | None = None
    silent_before: float = 0.0  # seconds of the losses that have ended

    def paused(self, now: float) -> float:
        """Seconds the other side has been silent in losses so far, this one included: a node's
        session clock stops for them, so an action does not time out while its result cannot come."""
        ongoing = now - self.last_heard if self.lost_since is not None and self.last_heard is not None else 0.0
        return self.silent_before + ongoing

    def heard(self, now: float) -> str | None:
        """A heartbeat came: the line to say if the link had been lost."""
        was_lost, before = self.lost_since is not None, self.last_heard
        self.last_heard, self.lost_since = now, None
        if not was_lost or before is None:
            return None
        self.silent_before += now - before
        return f"link to {self.other} back after {now - before:.1f} s of silence: going on"

    def check(self, now: float) -> str | None:
        """The line to say when the other side has just fallen silent (once per loss)."""
        if self.last_heard is None or self.lost_since is not None or now - self.last_heard < self.lost_after:
            return None
        self.lost_since = now
        return (f"link to {self.other} lost: nothing heard for {now - self.last_heard:.1f} s; "
                f"waiting up to {self.give_up_after:g} s")

    def given_up(self, now: float) -> str | None:
        """Why the session ends, once the other side has been silent for the give-up time."""
        if self.last_heard is None or now - self.last_heard < self.give_up_after:
            return None
        return f"{self.other} has not been heard for {now - self.last_heard:.0f} s (link lost)"
