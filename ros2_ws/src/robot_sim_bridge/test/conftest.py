"""Fixtures of the bridge's integration tests: a private graph with a running sim_bridge and an
in-process rclpy probe on the same domain (own Context, so tests do not share DDS state)."""
from __future__ import annotations

import os
import random
import threading
import time
from pathlib import Path

import pytest

CONFIG = Path(__file__).resolve().parents[1] / "config"
READY = r"sim_bridge ready"


class Probe:
    """Subscribes to the bridge's outputs, publishes its inputs, calls its services."""

    def __init__(self, domain_id: int):
        import rclpy
        from geometry_msgs.msg import PoseStamped, Vector3Stamped, WrenchStamped
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import JointState

        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ["ROS_DOMAIN_ID"] = str(domain_id)
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node("bridge_probe", context=self.ctx)
        self.lock = threading.Lock()
        self.joint_states: list = []
        self.displacement = None
        self.on_joint_state = None  # optional callback(msg) run in the executor thread
        self._closed = False
        self._clients: dict = {}
        # reliable (a sensor-data reader works too): a test must not lose samples it counts
        self.node.create_subscription(JointState, "joint_states", self._js, 100)
        self.node.create_subscription(Vector3Stamped, "tcp_displacement", self._disp, 10)
        self.latest_msgs: dict = {}
        for topic, mtype in (("tcp_pose", PoseStamped), ("applied_wrench", WrenchStamped)):
            self.node.create_subscription(mtype, topic,
                                          lambda m, t=topic: self.latest_msgs.__setitem__(t, m),
                                          10)
        self.pub_cmd = self.node.create_publisher(JointState, "joint_commands", 10)
        self.pub_wrench = self.node.create_publisher(WrenchStamped, "external_wrench", 10)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def _js(self, msg):
        with self.lock:
            self.joint_states.append(msg)
        if self.on_joint_state is not None:
            self.on_joint_state(msg)

    def _disp(self, msg):
        with self.lock:
            self.displacement = msg

    def latest(self):
        with self.lock:
            return self.joint_states[-1] if self.joint_states else None

    def sim_time(self) -> float:
        js = self.latest()
        return -1.0 if js is None else js.header.stamp.sec + 1e-9 * js.header.stamp.nanosec

    def wait_until(self, predicate, timeout: float = 20.0, what: str = "condition"):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            time.sleep(0.01)
        raise AssertionError(f"timed out waiting for {what}")

    def wait_sim(self, seconds: float, timeout: float = 30.0) -> None:
        """Wait until ``seconds`` more of sim time have passed."""
        self.wait_until(lambda: self.sim_time() >= 0.0, timeout, "joint_states")
        target = self.sim_time() + seconds
        self.wait_until(lambda: self.sim_time() >= target, timeout, f"sim time {target:.3f} s")

    def send_wrench(self, force, torque=(0.0, 0.0, 0.0), frame="base_link") -> None:
        from geometry_msgs.msg import WrenchStamped

        self.wait_until(lambda: self.pub_wrench.get_subscription_count() > 0, 20.0,
                        "external_wrench subscriber")
        msg = WrenchStamped()
        msg.header.frame_id = frame
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = map(float, force)
        msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = map(float, torque)
        self.pub_wrench.publish(msg)

    def send_command(self, names, positions, velocities=(), stamp_ns: int = 0) -> None:
        from sensor_msgs.msg import JointState

        msg = JointState(name=list(names), position=[float(x) for x in positions],
                         velocity=[float(x) for x in velocities])
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), 1_000_000_000)
        self.pub_cmd.publish(msg)

    def call(self, srv_type, name: str, request, timeout: float = 20.0, attempts: int = 3):
        """Call a service; the request is re-sent if no response comes within timeout/attempts
        (a response can be lost while DDS is still matching a new client's reader; every
        bridge service is idempotent)."""
        client = self._clients.get(name)
        if client is None:
            client = self._clients[name] = self.node.create_client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            raise AssertionError(f"service {name} not available")
        for _ in range(attempts):
            future = client.call_async(request)
            deadline = time.monotonic() + timeout / attempts
            while time.monotonic() < deadline and not future.done():
                time.sleep(0.01)
            if future.done():
                return future.result()
            client.remove_pending_request(future)
        raise AssertionError(f"no {name} response in {attempts} attempts")

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self.executor.shutdown()
        self._thread.join(5.0)
        self.node.destroy_node()
        self.ctx.try_shutdown()


@pytest.fixture
def bridge():
    """Factory: bridge(params=..., config=...) -> (graph, sim_bridge process, probe)."""
    from nullspace_stiffness_controller.process_graph import ProcessGraph, pick_domain_id

    made = []

    def start(params=None, config: str | None = "sia10f_planar.yaml"):
        # pick_domain_id() depends on the pid only; tests of other packages running at the
        # same time on this machine may land on the same domain. A second joint_states
        # publisher means exactly that: start again elsewhere.
        for attempt in range(4):
            graph = ProcessGraph(domain_id=pick_domain_id(random.SystemRandom().randrange(1 << 30)))
            made.append(graph)
            proc = graph.start_node("robot_sim_bridge", "sim_bridge", params=params or {},
                                    params_file=CONFIG / config if config else None,
                                    ready=READY, timeout=60.0)
            probe = Probe(graph.domain_id)
            made.append(probe)
            time.sleep(0.3)
            if probe.node.count_publishers("joint_states") <= 1:
                return graph, proc, probe
            probe.close()
            graph.stop()
        raise AssertionError("no free ROS_DOMAIN_ID found for the bridge test")

    yield start
    for item in reversed(made):
        if isinstance(item, Probe):
            item.close()
        else:
            item.stop()
