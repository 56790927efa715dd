"""P2's step count reads the controller's own x_d in effect (pure: no node is started)."""
import numpy as np

from stiffness_bringup.experiment.p2.summary import x_d_arrival


def test_arrival_between_the_last_state_short_of_x_end_and_the_first_at_it():
    t = np.arange(0.0, 1.0, 0.01)                     # 100 Hz controller states
    x_d = np.minimum(0.1 + 0.15 * t, 0.2)             # ramp at 0.15 m/s reaching 0.2 at t = 2/3
    got = x_d_arrival(t, x_d, 0.2, 0.15, after=0.0)
    assert abs(got - 2.0 / 3.0) < 1e-9, got


def test_a_late_delivered_last_point_moves_the_arrival():
    t = np.arange(0.0, 1.0, 0.01)
    x_d = np.minimum(0.1 + 0.15 * t, 0.2)
    x_d[(t > 0.6) & (t < 0.75)] = 0.19                 # the last points reached it at 0.75 s
    got = x_d_arrival(t, x_d, 0.2, 0.15, after=0.0)
    assert 0.74 <= got <= 0.75, got


def test_no_state_at_x_end_or_no_states_gives_none():
    t = np.arange(0.0, 1.0, 0.01)
    assert x_d_arrival(t, np.full(t.size, 0.1), 0.2, 0.15, after=0.0) is None
    assert x_d_arrival(t, np.array([]), 0.2, 0.15, after=0.0) is None
