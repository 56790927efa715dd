"""dJ/dq of a serial revolute chain, in closed form from J alone, and its O(n) contractions.

J6 is the 6 x n LOCAL_WORLD_ALIGNED Jacobian of the tool point p, columns ordered base to tip:
angular column a_j (the world joint axis), linear column Jv_j = a_j x (p - o_j). Joint k rotates
everything beyond it about a_k, hence (Jacobi identity for k <= j)

    dJv_j/dq_k = a_min(j,k) x Jv_max(j,k),     da_j/dq_k = a_k x a_j (k < j), 0 otherwise.   (*)

Objectives only ever need the contraction g_k = <W, dJ/dq_k>_F with a weight W (m x n) of the
task rows (a vector-Jacobian product). With C_j = Jv_j x Wv_j, D_j = Wv_j x a_j, E_j = a_j x Ww_j
(Wv, Ww: linear and angular rows of W embedded in 6 rows), (*) gives

    g_k = a_k . (sum_{j>=k} C_j + sum_{j>k} E_j) + Jv_k . sum_{j<k} D_j,

suffix and prefix sums: O(n) instead of the O(n^2) tensor. Likewise the second derivative of the
tool motion along a joint step v, h = sum_{k,j} v_k v_j dJ/dq_k[:, j] (so that
x(q + v) = x(q) + J v + h/2 + O(|v|^3)), with A'_j = v_j a_j, V'_j = v_j Jv_j,
w_j = sum_{k<=j} A'_k, R_j = sum_{k>j} V'_k:

    h_lin = sum_j (w_j x V'_j + A'_j x R_j),      h_ang = sum_j w_j x A'_j.

Units: J linear rows m/rad, angular rows rad/rad; dJ/dq per rad more.
"""
from __future__ import annotations

import numpy as np


def cross_cols(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Column-wise cross product of two (3, ...) arrays (cheaper than np.cross on small arrays)."""
    return np.stack((a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]))


class DerivativePlan:
    """Index tables and triangular matrices for one (n, task rows): built once per RobotModel.

    The contraction evaluates all the cross products of the module docstring at once on gathered
    (3, blocks*n) arrays (blocks: C = Jv x Wv, D' = A x Wv, E = A x Ww), then the suffix/prefix
    sums as one matrix product; ~12 NumPy calls whatever n is.
    """

    def __init__(self, n: int, rows: np.ndarray):
        rows = np.asarray(rows)
        self.n, self.rows, self.m = n, rows, len(rows)
        self.lin = bool(np.any(rows < 3))
        self.ang = bool(np.any(rows >= 3))
        j = np.arange(n)
        ge = (j[:, None] >= j[None, :]).astype(float)        # [j, k] = j >= k
        gt = (j[:, None] > j[None, :]).astype(float)         # j > k
        lt = (j[:, None] < j[None, :]).astype(float)         # j < k
        zero = np.zeros((n, n))
        # blocks: (J6 row base of P, W6 row base of Q, B-matrix row block)
        blocks = []
        if self.lin:
            blocks += [(0, 0, np.hstack((ge, zero))), (3, 0, np.hstack((zero, -lt)))]
        if self.ang:
            blocks += [(3, 3, np.hstack((gt, zero)))]
        self.B = np.vstack([b[2] for b in blocks])                       # (blocks*n, 2n)
        task_of_row = {int(r): t for t, r in enumerate(rows)}
        zero_slot = self.m * n

        def gather(base, shift, is_w):
            out = np.empty((3, n), dtype=np.intp)
            for i in range(3):
                r = base + (i + shift) % 3
                if is_w:
                    t = task_of_row.get(r)
                    out[i] = zero_slot if t is None else t * n + j
                else:
                    out[i] = r * n + j
            return out

        def stack(shift, is_w):
            return np.hstack([gather(b[1] if is_w else b[0], shift, is_w) for b in blocks])

        # Y'[i] = P[i+1] Q[i+2] - P[i+2] Q[i+1]
        self.P = np.stack((stack(1, False), stack(2, False)))          # (2, 3, blocks*n)
        self.Q = np.stack((stack(2, True), stack(1, True)))
        self.X = np.hstack((np.arange(3, 6)[:, None] * n + j, np.arange(3)[:, None] * n + j))
        # second order: Z = (J6 v) @ [Uc | Lr], Uc[k, j] = k <= j, Lr[k, j] = k > j
        self.UL = np.hstack(((j[:, None] <= j[None, :]).astype(float), gt))
        self.wbuf = np.zeros(self.m * n + 1)   # scratch for contract() (not thread-safe)
        self.vee_plus = np.array([5, 6, 1])    # S[1,2], S[2,0], S[0,1] in S.ravel()
        self.vee_minus = np.array([7, 2, 3])   # S[2,1], S[0,2], S[1,0]


class JacobianDerivatives:
    """dJ/dq at one configuration, given its 6 x n Jacobian J6 and the model's DerivativePlan.

    ``tensor`` is the full (n, m, n) array (built on first use), ``contract(W)`` the (n,) vector
    <W, dJ/dq_k>, ``second_order(v)`` the (m,) vector h(v) of the module docstring.
    """

    __slots__ = ("J6", "plan", "_tensor")

    def __init__(self, J6: np.ndarray, plan: DerivativePlan):
        self.J6 = np.ascontiguousarray(J6)
        self.plan = plan
        self._tensor = None

    @property
    def n(self) -> int:
        return self.plan.n

    @property
    def tensor(self) -> np.ndarray:
        if self._tensor is None:
            self._tensor = derivative_tensor(self.J6, self.plan.rows)
        return self._tensor

    def contract(self, W: np.ndarray) -> np.ndarray:
        """g_k = sum_{a, j} W[a, j] dJ/dq_k[a, j] for a weight W (m x n) on the task rows."""
        pl = self.plan
        buf = pl.wbuf                                # flattened W, then a zero slot for absent rows
        buf[:-1] = W.reshape(-1)
        P = self.J6.take(pl.P)
        Q = buf.take(pl.Q)
        PQ = P * Q
        T = (PQ[0] - PQ[1]) @ pl.B                   # [C U + E U_strict | -D' L]  (3, 2n)
        g2 = (self.J6.take(pl.X) * T).sum(axis=0)    # [A | Jv] . T, column-wise
        n = pl.n
        return g2[:n] + g2[n:]

    def second_order(self, v: np.ndarray) -> np.ndarray:
        """h(v) = sum_{k,j} v_k v_j dJ/dq_k[:, j] on the task rows (m,)."""
        pl = self.plan
        n = pl.n
        Jvv = self.J6 * v                            # [V'; A'] (6, n)
        Z = Jvv @ pl.UL                              # w = A' Uc, R = V' Lr
        w, Ap = Z[3:, :n], Jvv[3:]
        if not pl.ang:                               # translation rows only
            S = w @ Jvv[:3].T + Ap @ Z[:3, n:].T
            return (S.take(pl.vee_plus) - S.take(pl.vee_minus))[pl.rows]
        h6 = np.zeros(6)
        if pl.lin:
            S = w @ Jvv[:3].T + Ap @ Z[:3, n:].T
            h6[:3] = S.take(pl.vee_plus) - S.take(pl.vee_minus)
        S = w @ Ap.T
        h6[3:] = S.take(pl.vee_plus) - S.take(pl.vee_minus)
        return h6[pl.rows]


def derivative_tensor(J6: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """dJ/dq_k of the task rows, (n, m, n): entry [k] is the m x n matrix dJ/dq_k."""
    n = J6.shape[1]
    kk, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")   # [k, j]
    lo, hi = np.minimum(kk, jj), np.maximum(kk, jj)
    Jv, A = J6[:3], J6[3:]
    dv = cross_cols(A[:, lo], Jv[:, hi])                                # (3, k, j)
    dw = np.where(kk < jj, cross_cols(A[:, kk], A[:, jj]), 0.0)         # a_k x a_j for k < j
    d6 = np.concatenate((dv, dw), axis=0)                               # (6, k, j)
    return d6[rows].transpose(1, 0, 2)
