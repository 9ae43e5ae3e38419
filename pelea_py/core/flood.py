"""A flood of strangers' messages told apart from a neighbour's traffic, by their number in a second.

Another run on the same ROS domain sends a few dozen messages a second, which the run's trace sets
aside at once; a flood sends thousands, more than the trace takes, and fills its readers. Only a
flood makes the end of a run wait for the writers to offer again what a full reader refused (see
``pelea_py.app.session.drained``): waiting for a neighbour that never stops would end no run on time.
"""

from __future__ import annotations

from collections import deque

#: Strangers' messages within one second that make a flood (a neighbouring run sends a few dozen;
#: the trace takes several thousand a second).
FLOOD_RATE = 500


class FloodGauge:
    """Strangers' messages as they come; ``last`` is when the last one of a flood came: a message with
    ``rate - 1`` others within the second before it."""

    def __init__(self, rate: int = FLOOD_RATE) -> None:
        self.recent: deque[float] = deque(maxlen=rate)  # the arrival times of the last ``rate`` of them
        self.last: float | None = None

    def heard(self, now: float) -> None:
        self.recent.append(now)
        if len(self.recent) == self.recent.maxlen and now - self.recent[0] <= 1.0:
            self.last = now
