"""P1's scalings of the null-space step dq_N = -alpha P grad u (eqs 10-13).

- ``proportional`` (P1 eq 11, P2 eq 22): alpha = gamma ||dq_P|| / ||P grad u||, so the self-motion
  step is gamma times the primary step (no primary motion -> no self-motion).
- ``hard_limit`` (P1 eq 13): dq_N = -gamma P grad u, and if ||dq_N|| > dq_n_max it is rescaled to
  length dq_n_max (same direction). gamma [rad^2 per objective unit] is the gradient gain; the
  default gamma = inf always takes the full dq_n_max step along -P grad u (P1's CASE#1 runs with
  the limit active; see simulate.py).

All functions return (dq_N [rad], alpha) with dq_N = -alpha * P grad u.
"""
from __future__ import annotations

import math

import numpy as np

SCALINGS = ("hard_limit", "proportional")


def hard_limit(direction: np.ndarray, gamma: float, dq_n_max: float) -> tuple[np.ndarray, float]:
    """direction = P grad u. alpha = min(gamma, dq_n_max / ||direction||) (eq 13)."""
    norm = math.sqrt(np.dot(direction, direction))
    if norm == 0.0 or dq_n_max <= 0.0:
        return np.zeros_like(direction), 0.0
    alpha = min(gamma, dq_n_max / norm)
    return -alpha * direction, alpha


def proportional(direction: np.ndarray, dq_p: np.ndarray, gamma: float,
                 dq_n_max: float = math.inf) -> tuple[np.ndarray, float]:
    """alpha = gamma ||dq_P|| / ||direction|| (eq 11), then the hard limit (13) if dq_n_max < inf."""
    norm = math.sqrt(np.dot(direction, direction))
    if norm == 0.0:
        return np.zeros_like(direction), 0.0
    alpha = gamma * math.sqrt(np.dot(dq_p, dq_p)) / norm
    if alpha * norm > dq_n_max:
        alpha = dq_n_max / norm
    return -alpha * direction, alpha
