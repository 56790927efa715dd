"""A larger CPU share for a loop thread on the lock-stepped chain (standard library only).

The lock-stepped graph is one chain per physics step: the bridge steps and publishes, the
controller answers, the bridge steps again. On two cores shared with the recorder, the runner and
the DDS threads, each link of that chain waits for the scheduler after its wake-up. A loop thread
with a negative nice value gets the larger share whenever threads contend (Linux CFS weights:
nice -10 is ~9x nice 0), yet every other thread keeps running, so no process starves.

Measured here (``scripts/run_experiment.py --short --speed 0 --duration 10``, the bridge's and
the controller's loop threads changed by hand 4 s into the run, alternating runs):
- nice -10: speed_achieved 0.98 / 0.89 / 0.81, against 0.92 / 0.72 / 0.79 unchanged;
- SCHED_FIFO 10: 0.71 / 0.84 / 0.73 / 0.86 / 0.86, against 0.68 / 0.73 / 0.62 / 0.74 / 0.70.
SCHED_FIFO was the default for one commit and is not used: with two lock-stepped graphs on the
two cores (the test suite's two workers) their real-time threads wanted more than both cores,
and a normal-priority service thread did not answer within 180 s.

A nice value below 0 needs CAP_SYS_NICE (or an RLIMIT_NICE); without it ``set_nice`` returns
the reason and the thread keeps its nice value.
"""
from __future__ import annotations

import os
import threading


def set_nice(value: int) -> str:
    """The calling thread's nice value (-20 .. 19; Linux: per thread). Returns '' when done,
    else the reason (e.g. below 0 without CAP_SYS_NICE: the thread keeps its value)."""
    value = int(value)
    if not -20 <= value <= 19:
        return f"nice {value} outside -20..19"
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), value)
    except (OSError, AttributeError) as exc:
        return f"nice {value} refused: {exc}"
    return ""


def current_nice() -> int:
    """The calling thread's nice value."""
    return os.getpriority(os.PRIO_PROCESS, threading.get_native_id())


def nice_report(thread: str, value: int, error: str) -> tuple[str, str]:
    """(logger method name, text) saying how ``set_nice(value)`` went for ``thread`` (e.g.
    "physics loop"): 'info' when done, 'warning' with the reason and the fix when refused."""
    if error:
        return "warning", (f"{error}: the {thread} keeps its nice value (a lock-stepped graph is "
                           "then slower on a loaded machine; set loop_nice 0 to silence this, or "
                           "grant CAP_SYS_NICE)")
    return "info", f"{thread} thread at nice {value}"
