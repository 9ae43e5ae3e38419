"""A flood of strangers' messages told apart from a neighbour's traffic, by their number in a second.

Another run on the same ROS domain sends a few dozen messages a second, which the run's trace sets
aside at once; a flood sends thousands, more than the trace takes, and fills its readers. Only a
flood makes the end of a run wait for the writers to offer again what a full reader refused (see
``pelea_py.app.session.drained``): waiting for a neighbour that never stops would end no run on time.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Strangers' messages within one second that make a flood (a neighbouring run sends a few dozen;
#: the trace takes several thousand a second).
FLOOD_RATE = 500


@dataclass
class FloodGauge:
    """Strangers' messages counted per second of arrival; ``last`` is when the last one of a flood came."""

    rate: int = FLOOD_RATE
    second: float = float("-inf")  # when the second being counted began
    count: int = 0
    after_flood: bool = False  # the second before this one was a flood: its tail is the flood's too
    last: float | None = None

    def heard(self, now: float) -> None:
        if now - self.second >= 1.0:
            self.after_flood = now - self.second < 2.0 and self.count >= self.rate
            self.second, self.count = now, 0
        self.count += 1
        if self.count >= self.rate or self.after_flood:
            self.last = now
