"""A wall-clock time-out that counts only the time its polling loop was awake (no rclpy).

The rig's waits (a stalled /clock, a wrench the bridge does not apply, a stream that stops) give
up after a wall-clock limit. A plain deadline also expires while the waiting process itself is
starved (a loaded machine) or stopped (SIGSTOP): on waking it would blame the bridge for time in
which it could not look. :class:`AwakeTimer` sums the polling steps instead, each capped:

    elapsed = Σ min(t_k − t_{k−1}, cap)   (s, wall)

so a step longer than ``cap`` (the process was not running) counts only ``cap``; with a poll
period of a few ms, ``elapsed`` is the wall time in which the loop could have seen progress.
"""
from __future__ import annotations

import time


class AwakeTimer:
    """``expired()`` once ``limit`` s of awake polling passed since the start or ``reset()``."""

    def __init__(self, limit: float, cap: float = 0.05, clock=time.monotonic):
        self.limit = float(limit)
        self.cap = float(cap)
        self._clock = clock
        self._last = clock()
        self.elapsed = 0.0

    def reset(self) -> None:
        """Progress was seen: start counting again."""
        self._last = self._clock()
        self.elapsed = 0.0

    def expired(self) -> bool:
        """Add the step since the previous call (capped) and compare with the limit."""
        now = self._clock()
        self.elapsed += min(max(now - self._last, 0.0), self.cap)
        self._last = now
        return self.elapsed > self.limit
