"""Shared set-up of the identification integration tests: the bridge (P1's planar CASE#1 set-up,
lock-free fast pacing, /clock) and the identifier on sim time, plus an in-test rclpy client."""
from __future__ import annotations

import math
import os
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from nullspace_stiffness_controller.process_graph import ProcessGraph

HALF_PI = math.pi / 2
Q7_CASE1 = [0.6, HALF_PI, -HALF_PI, -1.7, 0.0, 1.2, 0.0]
BRIDGE = dict(real_time_factor=0.0, use_sim_time=False, initial_positions=Q7_CASE1,
              locked_joints=["joint_l", "joint_e", "joint_r", "joint_t"],
              locked_positions=[HALF_PI, -HALF_PI, 0.0, 0.0], pose_rate=1000.0)
CONFIG = Path(__file__).resolve().parents[1] / "config" / "identifier.yaml"


CONTROLLER = dict(use_sim_time=True)


def share(pkg: str) -> str:
    from ament_index_python.packages import get_package_share_directory
    return get_package_share_directory(pkg)


@contextmanager
def bridge_and_identifier(tmp_path, bridge_extra=None, ident_extra=None, controller=None):
    """The bridge (CASE#1 q_in), optionally the null-space controller (params ``controller``, on
    P1's planar config; the bridge then runs lock-step with it), and the identifier."""
    with ProcessGraph(log_dir=tmp_path) as graph:
        bridge = {**BRIDGE, **(bridge_extra or {})}
        if controller is not None:
            bridge.update(lockstep=True, lockstep_timeout=0.5)
        graph.start_node("robot_sim_bridge", "sim_bridge", params=bridge,
                         ready="sim_bridge ready", timeout=60)
        graph.start_node("stiffness_identification", "stiffness_identifier",
                         params_file=CONFIG, params={"use_sim_time": True, **(ident_extra or {})},
                         ready="stiffness_identifier ready", timeout=60)
        if controller is not None:
            graph.start_node(
                "nullspace_stiffness_controller", "nullspace_controller",
                params_file=f"{share('nullspace_stiffness_controller')}/config/sia10f_planar.yaml",
                params={**CONTROLLER, **controller}, ready="nullspace_controller ready", timeout=60)
        yield graph


class Client:
    """In-process rclpy node on the graph's domain (own Context, loopback-only discovery, set before
    init as the rules ask), spun in a background thread; ``call`` waits on a service future."""

    def __init__(self, graph, name="id_test_client", use_sim_time=True):
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ["ROS_DOMAIN_ID"] = str(graph.domain_id)
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=graph.domain_id)
        self.node = rclpy.create_node(name, context=self.context, parameter_overrides=[
            Parameter("use_sim_time", value=use_sim_time)])
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.received: dict[str, list] = {}
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()
        self._wait_discovered()

    def _wait_discovered(self, timeout: float = 15.0) -> None:
        """Let DDS discovery settle before the test calls anything: wait (bounded, never failing)
        until this node sees the bridge's tcp_displacement writer and the identifier's reader.
        Without it the first identify could be refused as 'no tcp_displacement received' when the
        identifier had not yet matched the bridge."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if (self.node.count_publishers("tcp_displacement") >= 1
                    and self.node.count_subscribers("tcp_displacement") >= 1):
                time.sleep(0.5)
                return
            time.sleep(0.05)

    def _spin(self):
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shutting down
                break

    def subscribe(self, topic, msg_type, qos=100) -> list:
        store = self.received.setdefault(topic, [])
        self.node.create_subscription(msg_type, topic, store.append, qos)
        return store

    def call(self, srv_type, name, request, timeout=180.0):
        client = self.node.create_client(srv_type, name)
        assert client.wait_for_service(timeout_sec=30.0), f"service {name} not available"
        future = client.call_async(request)
        end = time.monotonic() + timeout
        while not future.done() and time.monotonic() < end:
            time.sleep(0.01)
        assert future.done(), f"{name}: no answer within {timeout} s"
        return future.result()

    def now(self) -> float:
        return self.node.get_clock().now().nanoseconds * 1e-9

    def wait_sim(self, t, timeout=300.0) -> None:
        end = time.monotonic() + timeout
        while self.now() < t:
            assert time.monotonic() < end, f"sim time did not reach {t:.3f} s (now {self.now():.3f})"
            time.sleep(0.01)

    def close(self):
        import rclpy
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        self._thread.join(2.0)


@contextmanager
def client_node(graph, name="id_test_client", use_sim_time=True):
    c = Client(graph, name, use_sim_time)
    try:
        yield c
    finally:
        c.close()


def matrix(msg) -> np.ndarray:
    m = len(msg.axes)
    return np.array(msg.data).reshape(m, m)
