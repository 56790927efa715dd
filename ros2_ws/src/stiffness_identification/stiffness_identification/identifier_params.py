"""Parameters of ``stiffness_identifier``: defaults, descriptions with units, ranges, validation.

No rclpy: the node declares each :class:`Spec` with a descriptor and calls :func:`validate` from
its set-parameters callback, so a bad value is refused with the reason returned here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

TASK_AXES = ("x", "y", "z")   # tcp_displacement is a Vector3: translations only
WAVELET_MODES = ("symmetric", "smooth", "periodization", "reflect", "constant", "zero")
EXCITATIONS = ("rotating", "alternating")


@dataclass(frozen=True)
class Spec:
    name: str
    default: object
    description: str
    low: float | None = None
    high: float | None = None
    read_only: bool = False


SPECS = [
    # model and sensor
    Spec("task_axes", ["x", "y"], "task axes identified, a subset of x, y, z", read_only=True),
    Spec("active_joints", ["joint_s", "joint_u", "joint_b"],
         "joints of the stiffness model; every other joint in joint_states is locked at its "
         "measured angle", read_only=True),
    Spec("joint_stiffness", [4.92e4, 1.84e4, 5.5e3],
         "K_q of the active joints for the model predictions (N*m/rad)"),
    Spec("urdf_path", "", "URDF of the models; '' = share/robot_sim_bridge/urdf/sia10f.urdf",
         read_only=True),
    Spec("model_configuration", "measured",
         "q of the model predictions: measured (joint_states) or commanded (controller_state)"),
    Spec("sensor_resolution", 3e-6, "displacement sensor quantisation step (m)", 0.0, 1e-3),
    Spec("sensor_range", 0.01, "displacement sensor range (m); readings saturate at +-range/2",
         1e-6, 1.0),
    Spec("stale_timeout", 0.5, "an input older than this is stale (s, ROS time)", 1e-3, 60.0),
    Spec("wrench_frame", "base_link", "frame_id of the external_wrench commands"),
    Spec("wrench_rate", 200.0, "external_wrench publishing rate during excitations (Hz)", 1.0, 1e4),
    Spec("zero_sensor_first", True,
         "call the bridge's zero_sensor at zero force before a static plan or a column run"),
    # static identification
    Spec("settle_time", 1.0, "wait after each force change before averaging (s)", 0.0, 60.0),
    Spec("average_time", 0.5, "averaging window per excitation (s)", 1e-3, 60.0),
    Spec("default_forces", [74.0, 0.0, 0.0, 74.0],
         "default plan forces, row-major n x len(task_axes) (N): P1's Exc.#1 and Exc.#2"),
    Spec("min_force", 5.0, "a non-zero excitation weaker than this is refused (N)", 0.0, 1e4),
    Spec("min_counts", 10.0, "a response of fewer sensor counts is refused (counts)", 0.0, 1e6),
    Spec("max_condition", 100.0, "largest condition number of the excitation design", 1.0, 1e12),
    Spec("max_relative_uncertainty", 0.1, "estimates less certain than this are refused", 0.0, 1e3),
    # wavelet column (P1 Figs 12-13)
    Spec("column_force", [74.0, 0.0], "the constant force of a column run (N, task axes)"),
    Spec("column_sample_rate", 1000.0, "uniform resampling rate before the wavelet filter (Hz)",
         1.0, 1e5),
    Spec("wavelet", "db5", "wavelet of the low-pass (P1: db5)"),
    Spec("wavelet_level", 10, "approximation level kept (P1: 10); clamped to the series length",
         1, 20),
    Spec("wavelet_mode", "symmetric", "pywavelets signal extension mode"),
    Spec("result_dir", "", "if set, each column/online run is also saved there as .npz"),
    # online RLS
    Spec("online_excitation", "rotating", "online force pattern: rotating or alternating"),
    Spec("online_force", 74.0, "magnitude of the online excitation (N)", 0.0, 1e4),
    Spec("online_frequency", 1.0, "rotation / alternation frequency (Hz); keep well below the "
         "arm's first mode (~12 Hz here)", 1e-3, 100.0),
    Spec("online_time_constant", 0.7, "RLS forgetting time constant T (s): its lag; estimates are "
         "stamped T behind their newest sample", 1e-3, 1e3),
    Spec("online_publish_rate", 20.0, "stiffness_estimate rate of the online method (Hz)", 0.1, 1e3),
]
SPEC_BY_NAME = {s.name: s for s in SPECS}


def validate(values: dict) -> str | None:
    """Reason why this full set of values is not acceptable, or None."""
    for spec in SPECS:
        v = values[spec.name]
        if spec.low is not None and isinstance(v, (int, float)) and not isinstance(v, bool):
            if not (math.isfinite(v) and spec.low <= v <= spec.high):
                return f"{spec.name} = {v} outside [{spec.low}, {spec.high}]"
    axes = list(values["task_axes"])
    if not axes or any(a not in TASK_AXES for a in axes) or len(set(axes)) != len(axes):
        return f"task_axes must be distinct axes of {list(TASK_AXES)}, got {axes}"
    m = len(axes)
    k = list(values["joint_stiffness"])
    if len(k) != len(values["active_joints"]) or not all(math.isfinite(x) and x > 0 for x in k):
        return f"joint_stiffness needs {len(values['active_joints'])} positive values, got {k}"
    forces = list(values["default_forces"])
    if not forces or len(forces) % m or not all(math.isfinite(x) for x in forces):
        return f"default_forces needs a multiple of {m} finite values (rows of task axes), got {forces}"
    col = list(values["column_force"])
    if len(col) != m or not all(math.isfinite(x) for x in col) or math.hypot(*col) == 0:
        return f"column_force needs {m} finite values, not all zero, got {col}"
    if values["model_configuration"] not in ("measured", "commanded"):
        return "model_configuration must be measured or commanded"
    if values["wavelet_mode"] not in WAVELET_MODES:
        return f"wavelet_mode must be one of {list(WAVELET_MODES)}"
    if values["online_excitation"] not in EXCITATIONS:
        return f"online_excitation must be one of {list(EXCITATIONS)}"
    if values["online_excitation"] == "rotating" and m != 2:
        return "the online excitation rotates in a plane: it needs exactly 2 task axes"
    try:
        import pywt
        pywt.Wavelet(values["wavelet"])
    except ValueError:
        return f"unknown wavelet {values['wavelet']!r}"
    return None
