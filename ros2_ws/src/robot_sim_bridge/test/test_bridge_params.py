"""bridge_params / bridge_setup: parameter validation and the damping rule (no ROS)."""
import math

import numpy as np
import pytest
import yaml

from robot_sim_bridge import bridge_params as bp
from robot_sim_bridge.bridge_setup import joint_params, start_configuration

NAMES = ["joint_s", "joint_l", "joint_e", "joint_u", "joint_r", "joint_b", "joint_t"]
LOW, UP = [-3.1416, -1.91, -2.96, -2.35, -3.1416, -1.91, -3.1416], \
    [3.1416, 1.91, 2.96, 2.35, 3.1416, 1.91, 3.1416]


def defaults(**kw):
    values = {name: spec.default for name, spec in bp.PARAMETERS.items()}
    values.update(kw)
    return values


def test_defaults_and_shipped_configs_are_valid():
    from pathlib import Path

    assert bp.validate(defaults(), NAMES, LOW, UP) is None
    for name in ("sia10f_planar.yaml", "sia10f_planar_case2.yaml"):
        path = Path(__file__).resolve().parents[1] / "config" / name
        cfg = yaml.safe_load(path.read_text())["/**"]["ros__parameters"]
        assert set(cfg) <= set(bp.PARAMETERS)
        assert bp.validate(defaults(**cfg), NAMES, LOW, UP) is None
        q0, locks = start_configuration(defaults(**cfg), NAMES)
        assert [NAMES[i] for i, _ in locks] == ["joint_l", "joint_e", "joint_r", "joint_t"]
        assert q0[[1, 2, 4, 6]] == pytest.approx([math.pi / 2, -math.pi / 2, 0.0, 0.0])


@pytest.mark.parametrize("change,why", [
    ({"joint_stiffness": [1.0, 2.0, 3.0]}, "joint_stiffness needs 7 values"),
    ({"joint_friction": [-1.0] + [0.0] * 6}, "joint_friction must be >= 0"),
    ({"real_time_factor": -1.0}, "real_time_factor must be finite and >= 0"),
    ({"sensor_range": 0.0}, "sensor_range must be finite and > 0"),
    ({"initial_positions": [0.0, 2.5, 0, 0, 0, 0, 0.0]}, "initial_positions\\[1\\]"),
    ({"locked_joints": ["joint_q"]}, "unknown joints"),
    ({"locked_joints": ["joint_l"], "locked_positions": [0.1, 0.2]}, "2 angles for 1"),
    ({"locked_joints": ["joint_l"], "locked_positions": [2.0]}, "beyond"),
    ({"joint_backlash": [math.nan] * 7}, "NaN"),
])
def test_invalid_values_are_refused_with_a_reason(change, why):
    reason = bp.validate(defaults(**change), NAMES, LOW, UP)
    assert reason is not None
    import re
    assert re.search(why, reason), reason


def test_lock_angles_default_to_initial_positions():
    v = defaults(locked_joints=["joint_u"], initial_positions=[0, 0, 0, -1.2, 0, 0, 0.0])
    assert bp.lock_angles(v, NAMES) == [-1.2]


def test_auto_damping_only_where_negative():
    v = defaults(joint_damping=[-1.0, 5.0, -1.0, -1.0, -1.0, -1.0, -1.0], damping_ratio=0.5)
    inertia = np.full(7, 2.0)
    p = joint_params(v, inertia)
    k = np.array(bp.DEFAULT_STIFFNESS)
    assert p.damping[1] == 5.0
    assert p.damping[0] == pytest.approx(2 * 0.5 * math.sqrt(k[0] * 2.0))
