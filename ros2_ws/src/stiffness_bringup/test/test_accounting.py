"""experiment.accounting: the bridge's stop line and published vs recorded (pure, no ROS)."""
from stiffness_bringup.experiment import accounting

STOP = ("[INFO] [sim_bridge]: sim_bridge stopped at t = 2.000 s: re-anchors 0, lock-step time-outs 0, "
        "late commands 0, commands received 2000 / rejected 0; publish period over the last 2000 "
        "cycles: p50 1.0 ms")
COUNTS = ('; published per topic {"/joint_states": 2001, "/tcp_displacement": 2000, '
          '"/tcp_pose": 201, "/applied_wrench": 201, "/clock": 201}')


def test_the_bridges_own_counts_decide_what_was_published():
    bridge = accounting.bridge_figures(STOP + COUNTS, {})
    assert bridge["steps"] == 2000 and bridge["lockstep_timeouts"] == 0
    assert bridge["published"]["/tcp_displacement"] == 2000
    written = {"/joint_states": 2001, "/tcp_displacement": 2000, "/tcp_pose": 200,
               "/joint_commands": 2000}
    m = accounting.messages(bridge, written, written)
    # the step the stop cut short sent joint_states but no tcp_displacement: nothing lost there
    assert m["per_topic"]["/tcp_displacement"]["lost"] == 0
    assert m["per_topic"]["/joint_states"] == {"recorded": 2001, "received": 2001,
                                               "published": 2001, "lost": 0}
    assert m["per_topic"]["/tcp_pose"]["lost"] == 1           # a real loss is still a loss
    assert m["per_topic"]["/joint_commands"]["published"] == 2000
    assert m["lost_total"] == 1


def test_a_stop_line_without_counts_falls_back_to_one_joint_states_per_step():
    bridge = accounting.bridge_figures(STOP, {})
    assert bridge["published"] is None
    m = accounting.messages(bridge, {"/joint_states": 2000, "/tcp_pose": 200}, {})
    assert m["per_topic"]["/joint_states"]["published"] == 2000
    assert m["per_topic"]["/tcp_pose"]["published"] is None and m["lost_total"] == 0
