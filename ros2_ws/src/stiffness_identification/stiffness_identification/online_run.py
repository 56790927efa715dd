"""One online identification run (no rclpy): feeds the RLS with the displacement samples paired
with the force the bridge reported applying at that instant (zero-order hold on applied_wrench,
so the pairing has no publication lag), and keeps the history for the report.

A rotating excitation is fitted with the general structure and its lag removed (online_rls);
``lag`` = φ/ω is the response delay that this removed (s).

Validity of the running estimate: at least one excitation period and one time constant T have
passed since the start (every direction excited, the initial prior forgotten), and the RLS
covariance is well conditioned (``max_condition``).
"""
from __future__ import annotations

import numpy as np

from .online_rls import RecursiveCompliance, forgetting_factor


def pair_zoh(t, t_force, forces) -> np.ndarray | None:
    """Force in effect at each time t: the latest force sample at or before it (None if none)."""
    if len(t_force) == 0:
        return None
    i = np.searchsorted(t_force, t, side="right") - 1
    if np.any(i < 0):
        return None
    return np.asarray(forces)[i]


class OnlineRun:
    def __init__(self, m: int, t0: float, time_constant: float, sample_period: float,
                 period: float, force_scale: float, max_condition: float = 1e4,
                 rotating: bool = True):
        self.rls = RecursiveCompliance(m=m, forgetting=forgetting_factor(time_constant, sample_period),
                                       force_scale=max(force_scale, 1e-9),
                                       structure="general" if rotating else "symmetric")
        self.omega = 2.0 * np.pi / period if rotating else 0.0
        self.t0 = t0
        self.T = time_constant
        self.period = period
        self.max_condition = max_condition
        self.last_t = t0
        self.noise2 = 0.0
        self.history: list[tuple[float, np.ndarray, dict]] = []   # (t, K or None, models)

    def feed(self, t, dx, t_force, forces) -> int:
        """Update with displacement samples (t (k,), dx (k, m)) newer than the last one fed."""
        t = np.asarray(t, dtype=float)
        if t.size == 0:
            return 0
        t_force = np.asarray(t_force, dtype=float)
        if t_force.size == 0:
            return 0
        # only samples the force stream has reached: a later one would pair with a stale force
        keep = (t > self.last_t) & (t <= t_force[-1])
        t, dx = t[keep], np.asarray(dx)[keep]
        if t.size == 0:
            return 0
        f = pair_zoh(t, t_force, forces)
        if f is None:
            return 0
        a = 0.01
        for fi, di in zip(f, dx):
            err = self.rls.update(fi, di)
            self.noise2 = (1 - a) * self.noise2 + a * float(np.mean(err ** 2))
        self.last_t = float(t[-1])
        return int(t.size)

    @property
    def lag(self) -> float:
        """Response delay behind the rotating force (s): φ/ω; 0 for the alternating one."""
        return self.rls.phase / self.omega if self.omega else 0.0

    @property
    def noise(self) -> float:
        """RMS one-step prediction error (m): the displacement noise the estimate sees."""
        return float(np.sqrt(self.noise2))

    def validity(self, now: float) -> tuple[bool, str]:
        elapsed = now - self.t0
        warm = max(self.period, self.T)
        if elapsed < warm:
            return False, (f"warming up: {elapsed:.3g} s of {warm:.3g} s (one excitation period "
                           "and one time constant)")
        cond = self.rls.condition
        if not cond <= self.max_condition:
            return False, (f"excitation not spanning the task axes: RLS covariance condition "
                           f"{cond:.3g} > {self.max_condition:g}")
        return True, ""
