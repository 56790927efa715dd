"""The bridge's parameters: defaults, descriptions and validation (no rclpy).

``PARAMETERS`` lists every ROS parameter of ``sim_bridge`` (name -> Spec). ``validate``
checks a full set of values and returns the reason of the first problem (or None); the node
calls it from its set-parameters callback, so a bad value is refused with that reason.
Joint arrays are per joint in URDF order: joint_s, joint_l, joint_e, joint_u, joint_r,
joint_b, joint_t.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: P1's identified K_q for S, U, B (N m/rad); L, E, R, T are not identified in P1 and take
#: the value of the identified joint of the same size (S -> L, U -> E, B -> R, T).
DEFAULT_STIFFNESS = [4.92e4, 4.92e4, 1.84e4, 1.84e4, 5.5e3, 5.5e3, 5.5e3]
N_JOINTS = 7


@dataclass(frozen=True)
class Spec:
    default: object
    description: str
    read_only: bool = False
    #: for parameters without a default: "string_array" or "double_array" (unset = empty)
    type_name: str | None = None


PARAMETERS: dict[str, Spec] = {
    "urdf_path": Spec("", "URDF file; '' = share/robot_sim_bridge/urdf/sia10f.urdf", True),
    "gui": Spec(False, "open a PyBullet window (GUI) instead of DIRECT", True),
    "time_step": Spec(1e-3, "physics step (s)", True),
    "gravity": Spec(9.81, "gravity along -z of base_link (m/s^2)", True),
    "publish_clock": Spec(True, "publish /clock (sim time) every step", True),
    "real_time_factor": Spec(1.0, "sim seconds per wall second; 0 = as fast as possible"),
    "lockstep": Spec(False, "wait for the joint_commands stamped like each joint_states"),
    "lockstep_timeout": Spec(0.05, "longest wall-clock wait for that command (s)"),
    "initial_positions": Spec([0.0] * N_JOINTS, "start/reset angles, all joints (rad)"),
    "locked_joints": Spec(None, "joints locked at start and on reset (unset = none)",
                          type_name="string_array"),
    "locked_positions": Spec(None, "their lock angles (rad), one per locked joint; unset = "
                                   "their initial_positions", type_name="double_array"),
    "lock_speed": Spec(0.5, "speed at which a lock angle away from the joint is reached (rad/s)"),
    "joint_stiffness": Spec(list(DEFAULT_STIFFNESS), "torsion spring k_q per joint (N m/rad)"),
    "joint_damping": Spec([-1.0] * N_JOINTS, "damper d per joint (N m s/rad); < 0 = "
                                             "2 damping_ratio sqrt(k I_ii) at the start"),
    "damping_ratio": Spec(0.7, "damping ratio of the automatic damping"),
    "joint_friction": Spec([0.0] * N_JOINTS, "Coulomb friction per joint (N m)"),
    "joint_backlash": Spec([0.0] * N_JOINTS, "total backlash per joint (rad)"),
    "command_timeout": Spec(0.1, "no command for this long (sim s): hold position, qd_cmd = 0"),
    "max_force": Spec(1000.0, "largest accepted |external force| (N)"),
    "max_torque": Spec(200.0, "largest accepted |external torque| (N m)"),
    "sensor_resolution": Spec(3e-6, "laser sensor quantisation step (m)"),
    "sensor_range": Spec(0.01, "laser sensor measuring range (m), reading within +-range/2"),
    "sensor_noise": Spec(0.0, "laser sensor Gaussian noise std (m)"),
    "sensor_seed": Spec(0, "seed of the sensor noise", True),
    "sensor_rate": Spec(1000.0, "tcp_displacement rate (Hz), rounded to whole steps", True),
    "pose_rate": Spec(100.0, "tcp_pose and applied_wrench rate (Hz), rounded to steps", True),
}

_NON_NEGATIVE = ("real_time_factor", "lockstep_timeout", "sensor_resolution", "sensor_noise",
                 "damping_ratio", "command_timeout")
_POSITIVE = ("time_step", "lock_speed", "sensor_range", "sensor_rate", "pose_rate",
             "max_force", "max_torque")
_JOINT_ARRAYS = ("initial_positions", "joint_stiffness", "joint_damping", "joint_friction",
                 "joint_backlash")


def locked_list(values: dict) -> list[str]:
    """The locked joint names (an unset parameter is None: no locked joint)."""
    return [n for n in (values.get("locked_joints") or []) if n]


def lock_angles(values: dict, joint_names) -> list[float]:
    """Lock angle of each locked joint: locked_positions, or initial_positions when
    locked_positions is unset or empty."""
    names = locked_list(values)
    pos = list(values.get("locked_positions") or [])
    if pos:
        return [float(p) for p in pos]
    init = values["initial_positions"]
    return [float(init[list(joint_names).index(n)]) for n in names]


def validate(values: dict, joint_names, lower, upper) -> str | None:
    """Reason why ``values`` (every parameter) is not acceptable, or None if it is."""
    for name in _NON_NEGATIVE:
        if not (math.isfinite(values[name]) and values[name] >= 0.0):
            return f"{name} must be finite and >= 0, got {values[name]}"
    for name in _POSITIVE:
        if not (math.isfinite(values[name]) and values[name] > 0.0):
            return f"{name} must be finite and > 0, got {values[name]}"
    n = len(joint_names)
    for name in _JOINT_ARRAYS:
        arr = list(values[name])
        if len(arr) != n:
            return f"{name} needs {n} values (one per joint {list(joint_names)}), got {len(arr)}"
        if not all(math.isfinite(v) for v in arr):
            return f"{name} holds NaN or inf"
    for name in ("joint_stiffness", "joint_friction", "joint_backlash"):
        if min(values[name]) < 0.0:
            return f"{name} must be >= 0"
    for i, q in enumerate(values["initial_positions"]):
        if not lower[i] <= q <= upper[i]:
            return f"initial_positions[{i}] = {q} beyond [{lower[i]}, {upper[i]}]"
    names = locked_list(values)
    unknown = [x for x in names if x not in joint_names]
    if unknown:
        return f"locked_joints: unknown joints {unknown}"
    if len(set(names)) != len(names):
        return "locked_joints repeats a joint"
    pos = list(values.get("locked_positions") or [])
    if pos and len(pos) != len(names):
        return f"locked_positions has {len(pos)} angles for {len(names)} locked joints"
    for name, q in zip(names, lock_angles(values, joint_names)):
        i = list(joint_names).index(name)
        if not (math.isfinite(q) and lower[i] <= q <= upper[i]):
            return f"lock angle {q} of {name} beyond [{lower[i]}, {upper[i]}]"
    return None
