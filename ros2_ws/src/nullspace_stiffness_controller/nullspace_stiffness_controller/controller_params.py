"""The parameters of the ``nullspace_controller`` node: names, defaults, units, ranges (no rclpy).

The node turns each :class:`ParamSpec` into a ParameterDescriptor (description with the unit,
floating-point/integer range, read-only flag) and calls :func:`check_value` from its
set-parameters callback, so the rules live here and are tested without ROS. Cross-parameter rules
that need the robot model (sizes of ``desired_stiffness`` and ``joint_stiffness_model``) are
checked by the node with :mod:`stiffness_input` and :func:`check_joint_stiffness`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .core.p1 import K_Q_P1, K_XD_P1, PLANAR_ACTIVE
from .stiffness_input import StiffnessLimits, check_stiffness

TASK_AXES = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class ParamSpec:
    name: str
    default: object
    description: str
    unit: str = ""
    low: float | None = None  # inclusive range of a number (or of every element of a number list)
    high: float | None = None
    choices: tuple[str, ...] = field(default_factory=tuple)
    read_only: bool = False

    @property
    def full_description(self) -> str:
        unit = f" [{self.unit}]" if self.unit else ""
        choices = f" One of {list(self.choices)}." if self.choices else ""
        return f"{self.description}{unit}.{choices}"


SPECS: tuple[ParamSpec, ...] = (
    ParamSpec("urdf_path", "", "URDF of the arm; empty = share/robot_sim_bridge/urdf/sia10f.urdf",
              read_only=True),
    ParamSpec("tool_frame", "tcp", "URDF frame whose position is the primary task", read_only=True),
    ParamSpec("active_joints", list(PLANAR_ACTIVE),
              "Joints the controller moves; every other URDF joint is locked in the model at the "
              "angle first read from joint_states", read_only=True),
    ParamSpec("task_axes", ["x", "y"], "Task coordinates of the tool, base-aligned (rotation axes "
              "must be all of rx, ry, rz)", choices=TASK_AXES, read_only=True),
    ParamSpec("desired_stiffness", [float(v) for v in np.diag(K_XD_P1)],
              "Desired tool stiffness K_xd: m*m row-major or m diagonal values (SPD)",
              unit="N/m, N/rad, N*m/rad"),
    ParamSpec("joint_stiffness_model", [float(v) for v in np.diag(K_Q_P1)],
              "Joint stiffness K_q per active joint used by the K_x models and objectives",
              unit="N*m/rad", low=1e-3, high=1e9),
    ParamSpec("stiffness_model", "compliance", "K_x model published and used by stiffness_error: "
              "compliance (J K_q^-1 J^T)^-1 or paper (P1 eq 8, J+^T K_q J+)",
              choices=("compliance", "paper")),
    ParamSpec("objective", "offdiag", "Objective u(q) whose gradient drives the null-space motion",
              choices=("offdiag", "stiffness_error")),
    ParamSpec("scaling", "hard_limit", "Null-space step scaling: P1 eq 13 hard limit or eq 11 "
              "proportional to the primary step", choices=("hard_limit", "proportional")),
    ParamSpec("max_nullspace_speed", 0.05, "Largest null-space joint speed |dq_N|/dt (P1: 0.01 rad "
              "per 0.2 s iteration)", unit="rad/s", low=0.0, high=3.0),
    ParamSpec("nullspace_ramp_time", 0.2, "Whenever null-space motion (re)starts (start-up, "
              "enable, resume after a hold) its speed limit rises linearly from 0 to "
              "max_nullspace_speed over this time (0 = velocity step)", unit="s", low=0.0,
              high=10.0),
    ParamSpec("gamma", 1e9, "proportional scaling: ratio |dq_N| / |dq_P| (P1 eq 11); hard_limit: "
              "gradient gain, dq_N = -gamma P grad u before the eq 13 limit (the default is so "
              "large that the limit is always active, as in P1's CASE#1)",
              unit="1 or rad^2 per objective unit", low=1e-12, high=1e12),
    ParamSpec("primary_gain", 1.0, "Fraction of the task error x_d - fk(q_cmd) corrected per cycle "
              "(dq_P = J+ (dx + gain e))", unit="1 per cycle", low=0.0, high=1.0),
    ParamSpec("rate", 1000.0, "Command rate (cycles per second of the node clock)", unit="Hz",
              low=1.0, high=5000.0, read_only=True),
    ParamSpec("state_rate", 100.0, "controller_state publication rate", unit="Hz", low=0.1,
              high=1000.0, read_only=True),
    ParamSpec("stiffness_filter_time", 0.5, "Time constant of the first-order blending of K_xd "
              "changes (0 = step)", unit="s", low=0.0, high=600.0),
    ParamSpec("watchdog_timeout", 0.05, "joint_states older than this hold the command", unit="s",
              low=1e-3, high=10.0),
    ParamSpec("loop_mode", "auto", "What drives a cycle: wall = own 1/rate thread on the monotonic "
              "clock; timer = an rclpy timer in the executor (for comparison); joint_states = "
              "each joint_states message (one cycle per 1/rate of its stamps, every message "
              "answered with a command carrying its stamp, for the bridge's lockstep); "
              "auto = joint_states under use_sim_time, else wall",
              choices=("auto", "wall", "timer", "joint_states"), read_only=True),
    ParamSpec("realtime_priority", 0, "SCHED_FIFO priority of the wall-mode loop thread (0 = "
              "normal scheduling; needs CAP_SYS_NICE, else a warning and normal scheduling)",
              low=0, high=98, read_only=True),
    ParamSpec("stiffness_symmetry_tolerance", 1e-6, "Largest relative asymmetry |K - K^T|/|K| of "
              "an accepted K_xd", unit="1", low=0.0, high=1.0),
    ParamSpec("stiffness_max", 1e9, "Largest |entry| of an accepted K_xd",
              unit="N/m, N*m/rad", low=1.0, high=1e15),
    ParamSpec("pinv_damping", 1e-6, "Largest damping lambda^2 of the pseudo-inverse, reached at a "
              "singularity", unit="m^2", low=0.0, high=1.0, read_only=True),
)

SPEC_BY_NAME = {s.name: s for s in SPECS}


def check_value(name: str, value: object) -> str:
    """Reason ``value`` is not acceptable for parameter ``name`` ('' if it is)."""
    spec = SPEC_BY_NAME.get(name)
    if spec is None:
        return ""
    if spec.choices:
        values = list(value) if isinstance(value, (list, tuple)) else [value]
        bad = [v for v in values if v not in spec.choices]
        if bad:
            return f"{name}: {bad} not in {list(spec.choices)}"
        if isinstance(value, (list, tuple)) and len(set(values)) != len(values):
            return f"{name}: repeated entries in {values}"
    if spec.low is not None or spec.high is not None:
        values = list(value) if isinstance(value, (list, tuple)) else [value]
        for v in values:
            if not isinstance(v, (int, float)) or not math.isfinite(float(v)):
                return f"{name}: {v!r} is not a finite number"
            if spec.low is not None and v < spec.low or spec.high is not None and v > spec.high:
                return f"{name}: {v} outside [{spec.low}, {spec.high}] {spec.unit}".rstrip()
    if name == "active_joints" and len(set(value)) != len(value):
        return f"active_joints: repeated entries in {list(value)}"
    return ""


def check_joint_stiffness(values: Sequence[float], n: int) -> str:
    """Reason a joint_stiffness_model is unusable for n active joints ('' if usable)."""
    reason = check_value("joint_stiffness_model", list(values))
    if reason:
        return reason
    if len(values) != n:
        return (f"joint_stiffness_model has {len(values)} values; expected {n} "
                "(one per active joint)")
    return ""


def stiffness_limits(values: dict) -> StiffnessLimits:
    """StiffnessLimits from the parameter values (stiffness_symmetry_tolerance, stiffness_max)."""
    return StiffnessLimits(symmetry_tol=float(values["stiffness_symmetry_tolerance"]),
                           max_magnitude=float(values["stiffness_max"]))


def check_all(values: dict, changed: Sequence[str] | None = None) -> str:
    """First reason the parameter set ``values`` is not usable ('' if usable).

    ``changed``: names to check (default: all); sizes follow active_joints and task_axes.
    """
    names = list(values) if changed is None else list(changed)
    n, m = len(values["active_joints"]), len(values["task_axes"])
    for name in names:
        value = values[name]
        if name == "desired_stiffness" or (name in ("stiffness_symmetry_tolerance", "stiffness_max")
                                           and "desired_stiffness" not in names):
            reason = check_value(name, value)
            if reason:
                return reason
            _, reason = check_stiffness(list(values["desired_stiffness"]), m,
                                        stiffness_limits(values))
            if reason:
                return f"desired_stiffness: {reason}"
        elif name == "joint_stiffness_model":
            reason = check_joint_stiffness(list(value), n)
        else:
            reason = check_value(name, value)
        if reason:
            return reason
    return ""
