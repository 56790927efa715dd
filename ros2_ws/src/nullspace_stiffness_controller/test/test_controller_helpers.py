"""Watchdog, loop timing statistics, the deadline loop and the parameter rules (no ROS)."""
import math
import time

import numpy as np
import pytest

from nullspace_stiffness_controller.runtime.control_loop import DeadlineLoop
from nullspace_stiffness_controller.runtime.params import SCHEMA, check_joint_stiffness
from nullspace_stiffness_controller.runtime.loop_stats import LoopStats
from nullspace_stiffness_controller.runtime.watchdog import JointStateWatchdog

ACTIVE = ["joint_s", "joint_u", "joint_b"]
ALL = ["joint_s", "joint_l", "joint_e", "joint_u", "joint_r", "joint_b", "joint_t"]


def test_watchdog_fresh_stale_missing():
    w = JointStateWatchdog(ACTIVE, max_age=0.05)
    assert not w.check(0.0).ok and "no joint_states" in w.check(0.0).reason
    assert w.update(ALL, [0.1 * i for i in range(7)], receipt=1.0) == ""
    assert w.check(1.049).ok
    st = w.check(1.051)
    assert not st.ok and "stale" in st.reason and "51.0 ms" in st.reason
    np.testing.assert_allclose(w.active_positions(), [0.0, 0.3, 0.5])
    reason = w.update([n for n in ALL if n != "joint_u"], [0.0] * 6, receipt=1.06)
    assert "missing active joint(s) ['joint_u']" in reason
    assert not w.check(1.06).ok
    reason = w.update(ALL, [0.0, 0, 0, math.nan, 0, 0, 0], receipt=1.07)
    assert "non-finite" in reason and not w.check(1.07).ok
    assert "2 positions" in w.update(ALL, [0.0, 0.0], receipt=1.075)
    assert w.update(ALL, [0.0] * 7, receipt=1.08) == ""
    assert w.check(1.1).ok and w.check(1.0).ok        # clock skew: age 0, not negative


def test_loop_stats_percentiles():
    s = LoopStats(window=100)
    t = 0.0
    for i in range(1001):
        s.record(t, 50e-6 if i % 100 else 150e-6)
        t += 1e-3 if i % 50 else 3e-3
    summ = s.summary()
    assert summ.count == 1001
    assert summ.period_p50 == pytest.approx(1e-3, abs=1e-6)
    assert summ.period_max == pytest.approx(3e-3, abs=1e-9)
    assert summ.compute_p50 == pytest.approx(50e-6, abs=1e-6)
    assert summ.compute_max == pytest.approx(150e-6)
    assert summ.rate == pytest.approx(1000 / t_span(s), rel=1e-9)
    assert s.window_rate() == pytest.approx(1000.0, rel=0.05)


def t_span(s):
    return s._last - s._first


class FakeTime:
    """A clock that only advances when the loop sleeps or 'computes' (deterministic)."""

    def __init__(self):
        self.t = 100.0

    def clock(self):
        return self.t

    def sleep(self, dt):
        self.t += dt


def run_fake_loop(period, compute, n, max_lag=0.02):
    ft = FakeTime()
    starts = []
    loop = DeadlineLoop(period, None, max_lag=max_lag, clock=ft.clock, sleep=ft.sleep)

    def step(t):
        starts.append(t)
        ft.t += compute(len(starts))
        if len(starts) >= n:
            loop._stop.set()

    loop.step = step
    loop._run()
    return np.array(starts), loop


def test_deadline_loop_absolute_deadlines():
    # compute time varies 0..0.9 ms, sometimes 1.5 ms (late): starts stay on t0 + k T on average
    starts, loop = run_fake_loop(1e-3, lambda k: 1.5e-3 if k % 50 == 0 else (k % 10) * 1e-4, 2001)
    assert loop.overruns == 0
    # lateness of each start relative to the schedule t0 + k T: never early, never accumulating
    # (a relative re-arm would drift by 0.5 ms at every late cycle: 20 ms over this run)
    phase = (starts - starts[0]) - np.arange(len(starts)) * 1e-3
    assert phase.min() >= -1e-9 and phase.max() <= 0.5e-3 + 1e-9
    assert (len(starts) - 1) / (starts[-1] - starts[0]) == pytest.approx(1000.0, rel=1e-3)


def test_deadline_loop_skips_after_long_stall():
    starts, loop = run_fake_loop(1e-3, lambda k: 0.05 if k == 100 else 1e-4, 300)
    assert loop.overruns == 50          # a 50 ms stall: 50 cycles skipped, no burst of catch-up
    assert np.diff(starts).max() == pytest.approx(0.05 + 1e-3, abs=1e-6)


def test_deadline_loop_survives_exceptions():
    errors = []

    def bad(t):
        raise RuntimeError("boom")

    loop = DeadlineLoop(1e-3, bad, on_error=errors.append)
    loop.start()
    time.sleep(0.05)
    assert loop.running
    loop.stop()
    assert len(errors) > 5 and str(errors[0]) == "boom"


def test_deadline_loop_after_step_is_outside_the_compute_time():
    # the step computes 0.2 ms, its after step 0.5 ms: compute figures 0.2 ms, the schedule holds
    ft = FakeTime()
    calls, errors = [], []

    def step(t):
        calls.append(("step", t))
        ft.t += 2e-4

    def after(t):
        calls.append(("after", t))
        ft.t += 5e-4
        if len(calls) == 10:
            raise RuntimeError("after failed")
        if len(calls) >= 400:
            loop._stop.set()

    loop = DeadlineLoop(1e-3, step, clock=ft.clock, sleep=ft.sleep, after=after,
                        on_error=errors.append)
    loop._run()
    kinds = [k for k, _ in calls]
    assert kinds == ["step", "after"] * 200          # each after follows its step, same t
    assert all(calls[i][1] == calls[i + 1][1] for i in range(0, len(calls), 2))
    assert loop.stats.summary().compute_max == pytest.approx(2e-4, abs=1e-9)
    assert loop.overruns == 0 and [str(e) for e in errors] == ["after failed"]
    starts = np.array([t for k, t in calls if k == "step"])
    assert np.diff(starts) == pytest.approx(1e-3, abs=1e-9)


def check_value(name, value):
    return SCHEMA.check(name, value)


def test_param_rules():
    names = list(SCHEMA.names)
    assert len(names) == len(set(names))
    assert check_value("max_nullspace_speed", 0.05) == ""
    assert "outside" in check_value("max_nullspace_speed", -1.0)
    assert "not in" in check_value("objective", "magic")
    assert "not in" in check_value("task_axes", ["x", "w"])
    assert "repeated" in check_value("task_axes", ["x", "x"])
    assert "non-finite" in check_value("gamma", float("nan"))      # stiffness_params' wording
    assert check_joint_stiffness([4.92e4, 1.84e4, 5.5e3], 3) == ""
    assert "expected 3" in check_joint_stiffness([4.92e4, 1.84e4], 3)
    assert "outside" in check_joint_stiffness([4.92e4, -1.0, 5.5e3], 3)
