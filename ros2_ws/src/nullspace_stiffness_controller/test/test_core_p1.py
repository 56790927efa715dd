"""P1 planar map and Table I constants."""
import numpy as np

from nullspace_stiffness_controller.core import p1
from nullspace_stiffness_controller.core.robot_model import RobotModel


def test_planar_map_round_trip():
    q = np.array([0.6, -1.7, 1.2])
    joints = p1.planar_to_joints(q)
    assert list(joints) == p1.JOINTS_7
    assert joints["joint_l"] == np.pi / 2 and joints["joint_e"] == -np.pi / 2
    np.testing.assert_array_equal(p1.joints_to_planar(joints), q)
    np.testing.assert_array_equal(p1.joints_to_planar([joints[n] for n in p1.JOINTS_7]), q)


def test_full_model_at_mapped_joints_equals_planar_model():
    full = RobotModel.from_urdf(task_axes=("x", "y", "z"))
    planar = p1.planar_model()
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 3)
        q7 = np.array(list(p1.planar_to_joints(q).values()))
        np.testing.assert_allclose(full.fk(q7), [*planar.fk(q), p1.Z_PLANE], atol=1e-12)
        # the active columns of the full Jacobian are the planar Jacobian; z row is zero
        J7 = full.jacobian(q7)[:, [0, 3, 5]]
        np.testing.assert_allclose(J7[:2], p1.planar_jacobian_eq15(q), atol=1e-9)
        np.testing.assert_allclose(J7[2], 0.0, atol=1e-12)


def test_documented_pose_of_environment_brief():
    full = RobotModel.from_urdf(task_axes=("x", "y", "z"))
    np.testing.assert_allclose(full.fk([0.6, np.pi / 2, -np.pi / 2, -1.7, 0, 1.2, 0]),
                               [0.73404, -0.09011, 0.36], atol=1e-5)


def test_paper_numbers_are_si():
    assert p1.PAPER_CASE1["K_x_in"][0, 0] == 404.93e3
    assert p1.K_Q_P1[0, 0] == 4.92e4 and p1.K_XD_P1[1, 1] == 1e5
