"""SCHED_FIFO for a loop thread that blocks every cycle (standard library only).

The lock-stepped graph is one chain per physics step: the bridge steps and publishes, the
controller answers, the bridge steps again. On two cores shared with the identifier, the
recorder and the DDS threads, each link of that chain waits for the scheduler after its wake-up.
A loop thread at SCHED_FIFO runs as soon as its message is there (Linux: a real-time thread
preempts every normal one). Measured here (``scripts/run_experiment.py --short --speed 0
--duration 10``, five runs each, the bridge's and the controller's loop threads switched by
``chrt`` 4 s into the run): speed_achieved 0.80 mean (0.71-0.86) against 0.69 (0.62-0.74).

Only for a thread that blocks every cycle (a lock-step wait, a paced sleep): a SCHED_FIFO thread
that never blocks holds its core against every normal thread (Linux's RT throttling,
``/proc/sys/kernel/sched_rt_runtime_us``, still leaves them 5 %). ``set_fifo(0)`` returns the
thread to normal scheduling.
"""
from __future__ import annotations

import os


def set_fifo(priority: int) -> str:
    """The calling thread to SCHED_FIFO at ``priority`` (1-98), or to normal scheduling
    (SCHED_OTHER) for 0. Returns '' when done, else the reason (e.g. no CAP_SYS_NICE and no
    rtprio limit: the thread keeps its scheduling)."""
    priority = int(priority)
    if not 0 <= priority <= 98:
        return f"SCHED_FIFO priority {priority} outside 0..98"
    try:
        if priority == 0:
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        else:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (OSError, AttributeError) as exc:
        return f"SCHED_FIFO {priority} refused: {exc}"
    return ""


def current_policy() -> str:
    """'fifo N' or 'normal': the calling thread's scheduling (for logs and tests)."""
    try:
        if os.sched_getscheduler(0) == os.SCHED_FIFO:
            return f"fifo {os.sched_getparam(0).sched_priority}"
    except (OSError, AttributeError):
        pass
    return "normal"
