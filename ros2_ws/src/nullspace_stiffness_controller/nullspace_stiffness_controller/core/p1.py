"""P1's planar set-up on the SIA10F and its Table I (Lukic & Petrovic, Assembly Automation 2019).

Map between P1's planar angles and the robot (documented, tested): lock L = +pi/2, E = -pi/2,
R = 0, T = 0; then

    (joint_s, joint_u, joint_b) = (q1, q2, q3)     exactly (no offset, no sign change),

the S, U, B axes are vertical (+z in base_link), and the tcp moves in the horizontal plane
z = 0.36 m with planar link lengths l = (0.36, 0.36, 0.275) m (0.275 = 0.155 flange + 0.12 pin).

Units: SI (rad, m, N, N/m, N*m/rad). The paper prints K_x in N/mm; the N/mm originals are kept
in ``PAPER_CASE1["n_per_mm"]`` only for printed comparisons. The paper's joint stiffness unit
("Nm/rad") is read as kN*m/rad (see shared/reference/papers.md): K_q = diag(4.92e4, 1.84e4, 5.5e3).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from math import pi

import numpy as np

from .robot_model import RobotModel

JOINTS_7 = ["joint_s", "joint_l", "joint_e", "joint_u", "joint_r", "joint_b", "joint_t"]
PLANAR_LOCKED = {"joint_l": pi / 2, "joint_e": -pi / 2, "joint_r": 0.0, "joint_t": 0.0}
PLANAR_ACTIVE = ["joint_s", "joint_u", "joint_b"]
L_P1 = (0.36, 0.36, 0.275)  # planar link lengths [m]
Z_PLANE = 0.36              # height of the tool plane above base_link [m]

K_Q_P1 = np.diag([4.92e4, 1.84e4, 5.5e3])  # identified joint stiffness [N*m/rad]
K_XD_P1 = np.diag([1e5, 1e5])              # desired TCP stiffness, 100 N/mm [N/m]
EXC1 = np.array([74.0, 0.0])               # hanging weight along x [N]
EXC2 = np.array([0.0, 74.0])               # hanging weight along y [N]
N_PER_MM = 1e3                             # 1 N/mm = 1e3 N/m


@dataclass(frozen=True)
class Case:
    """One column of P1's Table I (SI): planar q_in [rad], x_d [m] as printed (3 digits),
    primary task command dx [m], null-space step limit dq_n_max [rad per iteration]."""
    q_in: np.ndarray
    x_d: np.ndarray
    dq_n_max: float = 0.01
    dx: np.ndarray = field(default_factory=lambda: np.zeros(2))
    K_xd: np.ndarray = field(default_factory=lambda: K_XD_P1.copy())


CASES = {
    1: Case(q_in=np.array([0.60, -1.70, 1.20]), x_d=np.array([0.734, -0.090])),
    2: Case(q_in=np.array([0.455, -1.258, 0.472]), x_d=np.array([0.834, -0.190])),
}


def _n_per_mm(a) -> np.ndarray:
    return np.asarray(a, dtype=float) * N_PER_MM


# P1's published CASE#1 simulation results (Sec. 4, Figs 9-11). "crossing": the iteration where
# k_x12 crosses zero (K_x_opt); "steady": where the run settles (K_x_steady).
_PAPER_N_PER_MM = {
    "K_x_in": [[404.93, -113.73], [-113.73, 71.91]],
    "K_x_crossing": [[130.7, 0.0], [0.0, 44.7]],
    "K_x_steady": [[106.4, 21.42], [21.42, 45.71]],
}
PAPER_CASE1 = {
    "K_x_in": _n_per_mm(_PAPER_N_PER_MM["K_x_in"]),          # [N/m]
    "K_x_crossing": _n_per_mm(_PAPER_N_PER_MM["K_x_crossing"]),
    "K_x_steady": _n_per_mm(_PAPER_N_PER_MM["K_x_steady"]),
    "crossing_iteration": 100,
    "steady_iteration": 172,
    "phi_deg": {"in": {"exc1": 58.0, "exc2": -15.0}, "steady": {"exc1": -25.0, "exc2": 12.0}},
    "n_per_mm": _PAPER_N_PER_MM,
}


def planar_to_joints(q_planar) -> dict[str, float]:
    """All 7 SIA10F joint angles [rad] for P1's planar (q1, q2, q3) [rad]."""
    q1, q2, q3 = (float(v) for v in np.asarray(q_planar, dtype=float).reshape(3))
    out = dict(PLANAR_LOCKED)
    out.update({"joint_s": q1, "joint_u": q2, "joint_b": q3})
    return {name: out[name] for name in JOINTS_7}


def joints_to_planar(joints) -> np.ndarray:
    """P1's (q1, q2, q3) [rad] from a {name: angle} dict or a 7-vector in JOINTS_7 order."""
    if isinstance(joints, dict):
        return np.array([float(joints[name]) for name in PLANAR_ACTIVE])
    v = np.asarray(joints, dtype=float).reshape(7)
    return v[[JOINTS_7.index(name) for name in PLANAR_ACTIVE]]


def planar_jacobian_eq15(q, l=L_P1) -> np.ndarray:
    """P1's eq (15): the 2 x 3 planar Jacobian [m/rad], q12 = q1+q2, q123 = q1+q2+q3."""
    q1, q2, q3 = np.asarray(q, dtype=float).reshape(3)
    l1, l2, l3 = l
    s1, s12, s123 = np.sin(q1), np.sin(q1 + q2), np.sin(q1 + q2 + q3)
    c1, c12, c123 = np.cos(q1), np.cos(q1 + q2), np.cos(q1 + q2 + q3)
    return np.array([
        [-l3 * s123 - l2 * s12 - l1 * s1, -l3 * s123 - l2 * s12, -l3 * s123],
        [l3 * c123 + l2 * c12 + l1 * c1, l3 * c123 + l2 * c12, l3 * c123],
    ])


def planar_fk(q, l=L_P1) -> np.ndarray:
    """Planar tool position (x, y) [m] of P1's 3R arm."""
    q1, q2, q3 = np.asarray(q, dtype=float).reshape(3)
    l1, l2, l3 = l
    return np.array([l1 * np.cos(q1) + l2 * np.cos(q1 + q2) + l3 * np.cos(q1 + q2 + q3),
                     l1 * np.sin(q1) + l2 * np.sin(q1 + q2) + l3 * np.sin(q1 + q2 + q3)])


def planar_model(urdf_path=None, **kwargs) -> RobotModel:
    """The SIA10F reduced to P1's planar 3R arm: active (S, U, B), task axes (x, y), tool tcp."""
    return RobotModel.from_urdf(urdf_path, tool_frame="tcp", task_axes=("x", "y"),
                                locked=PLANAR_LOCKED, **kwargs)
