"""Test helpers for the controller's integration tests: an in-process rclpy probe on a graph's
private domain (own rclpy Context, loopback-only discovery), spinning in a background thread."""
from __future__ import annotations

import math
import os
import threading
import time

import pytest

P1_Q_IN = {"joint_s": 0.6, "joint_l": math.pi / 2, "joint_e": -math.pi / 2, "joint_u": -1.7,
           "joint_r": 0.0, "joint_b": 1.2, "joint_t": 0.0}
JOINTS = ["joint_s", "joint_l", "joint_e", "joint_u", "joint_r", "joint_b", "joint_t"]


class Probe:
    """Subscribe, publish and call services from the test process on ``domain_id``."""

    def __init__(self, domain_id: int, use_sim_time: bool = False):
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter

        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(
            "test_probe", context=self.context,
            parameter_overrides=[Parameter("use_sim_time", value=use_sim_time)])
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.messages: dict[str, list] = {}
        self.lock = threading.Lock()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shutting down
                break

    def subscribe(self, topic: str, msg_type, qos=10, keep=None) -> list:
        store: list = []
        self.messages[topic] = store

        def cb(msg):
            with self.lock:
                store.append((time.monotonic(), msg))
                if keep and len(store) > keep:
                    del store[0]

        self.node.create_subscription(msg_type, topic, cb, qos)
        return store

    def latest(self, topic: str):
        with self.lock:
            store = self.messages[topic]
            return store[-1][1] if store else None

    def snapshot(self, topic: str) -> list:
        with self.lock:
            return [m for _, m in self.messages[topic]]

    def publisher(self, topic: str, msg_type, qos=10):
        return self.node.create_publisher(msg_type, topic, qos)

    def call(self, srv_type, name: str, request, timeout: float = 10.0):
        client = self.node.create_client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"service {name} not available")
        future = client.call_async(request)
        deadline = time.monotonic() + timeout
        while not future.done():
            if time.monotonic() > deadline:
                raise TimeoutError(f"service {name} did not answer")
            time.sleep(0.005)
        return future.result()

    def set_parameters(self, node_name: str, **values):
        """Through <node>/set_parameters (what ``ros2 param set`` calls): list of SetParametersResult."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        req = SetParameters.Request()
        req.parameters = [Parameter(k, value=v).to_parameter_msg() for k, v in values.items()]
        return self.call(SetParameters, f"/{node_name}/set_parameters", req).results

    def wait_for(self, predicate, timeout: float = 20.0, what: str = "condition"):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            value = predicate()
            if value:
                return value
            time.sleep(0.01)
        raise TimeoutError(f"timed out waiting for {what}")

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.context)
        self._thread.join(2.0)


@pytest.fixture
def make_probe():
    probes = []

    def make(domain_id: int, use_sim_time: bool = False) -> Probe:
        p = Probe(domain_id, use_sim_time)
        probes.append(p)
        return p

    yield make
    for p in probes:
        p.close()


@pytest.fixture(scope="session")
def probe_class():
    """The Probe class, for module-scoped fixtures (conftest is not importable by name)."""
    return Probe
