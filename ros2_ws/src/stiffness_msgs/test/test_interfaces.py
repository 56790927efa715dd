"""stiffness_msgs: the generated interfaces import, serialise, and cross between two real
node processes on a private, loopback-only DDS domain."""
import textwrap

import pytest

from nullspace_stiffness_controller.process_graph import ProcessGraph


def test_messages_roundtrip_cdr():
    from rclpy.serialization import deserialize_message, serialize_message
    from stiffness_msgs.msg import ControllerState, StiffnessEstimate, StiffnessMatrix

    k = StiffnessMatrix(axes=["x", "y"], data=[4.0493e5, -1.1373e5, -1.1373e5, 7.191e4])
    state = ControllerState(joint_names=["joint_s", "joint_u", "joint_b"], stiffness_model=k,
                            status=ControllerState.STATUS_STALE, status_reason="stale")
    est = StiffnessEstimate(method="static_lsq", valid=True, stiffness=k, sample_count=7)
    for msg, cls in ((k, StiffnessMatrix), (state, ControllerState), (est, StiffnessEstimate)):
        back = deserialize_message(serialize_message(msg), cls)
        assert back == msg
    assert ControllerState.STATUS_STALE == 3


def test_services_have_documented_fields():
    from stiffness_msgs.srv import Identify, LockJoints

    req = LockJoints.Request(joint_names=["joint_l"], positions=[0.0])
    assert req.joint_names == ["joint_l"] and not req.unlock
    assert hasattr(LockJoints.Response(), "message")
    ident = Identify.Request(include_negatives=True, settle_time=0.5)
    assert ident.forces == [] and ident.settle_time == 0.5
    assert Identify.Response().estimate.method == ""


TALKER = textwrap.dedent("""
    import rclpy
    from rclpy.node import Node
    from stiffness_msgs.msg import StiffnessMatrix
    rclpy.init()
    node = Node("k_talker")
    pub = node.create_publisher(StiffnessMatrix, "desired_stiffness", 10)
    def tick():
        pub.publish(StiffnessMatrix(axes=["x", "y"], data=[1.0e5, 2.5, 2.5, 3.0e4]))
    node.create_timer(0.05, tick)
    print("talker ready", flush=True)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
""")

LISTENER = textwrap.dedent("""
    import os, rclpy
    from rclpy.node import Node
    from stiffness_msgs.msg import StiffnessMatrix
    rclpy.init()
    node = Node("k_listener")
    got = []
    node.create_subscription(StiffnessMatrix, "desired_stiffness", got.append, 10)
    print("listener ready domain", os.environ["ROS_DOMAIN_ID"], flush=True)
    while rclpy.ok() and len(got) < 3:
        rclpy.spin_once(node, timeout_sec=0.1)
    print("received", got[-1].axes, list(got[-1].data), flush=True)
""")


@pytest.mark.ros
def test_stiffness_matrix_crosses_between_two_processes(tmp_path):
    with ProcessGraph(log_dir=tmp_path) as graph:
        listener = graph.start_python("listener", LISTENER, ready="listener ready")
        graph.start_python("talker", TALKER, ready="talker ready")
        listener.proc.wait(timeout=30)
        log = listener.log()
    assert listener.proc.returncode == 0, log
    assert "received ['x', 'y'] [100000.0, 2.5, 2.5, 30000.0]" in log
    assert f"domain {graph.domain_id}" in log
