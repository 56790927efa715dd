"""When a repeated message is due again, on a clock that may stall or jump back (no rclpy).

The identifier repeats its excitation on ``external_wrench`` every ``period`` s of ROS time from
a loop that wakes on its own schedule (the drain loop, every 5 ms wall or later). Once per wake:

    due      if due <= now, or due > now + period (the clock jumped back)
    next due = due + period   if due <= now < due + period   (on schedule, no drift)
             = now + period   otherwise                      (far behind, or after a jump back)

so it sends at most one message per wake and at most one per ``period`` of ROS time, never a
burst to catch up. Times in s.
"""
from __future__ import annotations


def repeat_due(now: float, due: float, period: float) -> tuple[bool, float]:
    """(send now?, the next due time) for a message due at ``due`` (s, ROS time)."""
    if now < due <= now + period:
        return False, due
    return True, (due if due <= now < due + period else now) + period
