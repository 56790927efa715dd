"""sim_bridge process at real_time_factor 1.0: joint_states holds 1 kHz (issue "Done when").

The machine is shared, so the bound is tolerant (mean >= 900 Hz over 2 s, sim time within 10 %
of wall time); scripts/bench_bridge.py prints the exact rate and period percentiles.
"""
import time

import numpy as np
import pytest


@pytest.mark.ros
def test_joint_states_at_1khz_in_real_time(bridge):
    graph, proc, probe = bridge(params={"real_time_factor": 1.0})
    probe.wait_sim(0.2)
    with probe.lock:
        probe.joint_states.clear()
    t0 = time.monotonic()
    time.sleep(2.0)
    with probe.lock:
        msgs = list(probe.joint_states)
    wall = time.monotonic() - t0
    stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in msgs])
    rate = len(msgs) / wall
    sim_rate = (stamps[-1] - stamps[0]) / wall
    print(f"\n[rate] joint_states {rate:.1f} Hz received over {wall:.2f} s; sim time ran at "
          f"{sim_rate:.3f} x wall; stamps missing {int(round((stamps[-1] - stamps[0]) / 1e-3)) + 1 - len(msgs)}")
    assert rate >= 900.0
    assert 0.9 <= sim_rate <= 1.1
    assert np.all(np.diff(stamps) > 0)
