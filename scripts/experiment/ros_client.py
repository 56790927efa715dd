"""The experiment runner's own ROS node: service calls, topic taps and waits in robot (sim) time.

It spins in a background thread; the protocol (``protocol.py``) runs in the main thread and calls
the blocking helpers here. It follows the bridge's ``/clock`` (``use_sim_time``), so "wait 40 s"
means 40 s of robot time whatever the simulation speed.
"""
from __future__ import annotations

import threading
import time

import numpy as np
import rclpy
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from rcl_interfaces.srv import SetParameters
from std_srvs.srv import SetBool, Trigger
from stiffness_msgs.msg import ControllerState, StiffnessEstimate
from stiffness_msgs.srv import Identify


class RunnerError(RuntimeError):
    """A step of the protocol failed; the message says which and why."""


class RunnerNode(Node):
    """Taps controller_state / tcp_pose / stiffness_estimate and calls the graph's services."""

    def __init__(self):
        super().__init__("experiment_runner",
                         parameter_overrides=[Parameter("use_sim_time", value=True)])
        self.group = ReentrantCallbackGroup()
        self.lock = threading.Lock()
        self.state: ControllerState | None = None
        self.states: list[ControllerState] = []
        self.record_states = False
        self.record_poses = False   # only while the arm moves with no identification running
        self.pose: np.ndarray | None = None
        self.poses: list[tuple[float, np.ndarray]] = []
        self.estimates: list[StiffnessEstimate] = []
        self.create_subscription(ControllerState, "controller_state", self._on_state, 50,
                                 callback_group=self.group)
        self.create_subscription(PoseStamped, "tcp_pose", self._on_pose, qos_profile_sensor_data,
                                 callback_group=self.group)
        self.create_subscription(StiffnessEstimate, "stiffness_estimate", self._on_estimate, 20,
                                 callback_group=self.group)
        self.wrench_pub = self.create_publisher(WrenchStamped, "external_wrench", 10)
        self.clients_: dict = {}
        self.executor_ = MultiThreadedExecutor(num_threads=3)
        self.executor_.add_node(self)
        self.thread = threading.Thread(target=self.executor_.spin, daemon=True)
        self.thread.start()

    # --- taps ---------------------------------------------------------------------------------
    def _on_state(self, msg: ControllerState) -> None:
        with self.lock:
            self.state = msg
            if self.record_states:
                self.states.append(msg)

    def _on_pose(self, msg: PoseStamped) -> None:
        p = np.array([msg.pose.position.x, msg.pose.position.y, msg.pose.position.z])
        with self.lock:
            self.pose = p
            if self.record_poses:
                self.poses.append((self.now(), p))

    def _on_estimate(self, msg: StiffnessEstimate) -> None:
        with self.lock:
            self.estimates.append(msg)

    # --- time ---------------------------------------------------------------------------------
    def now(self) -> float:
        """Robot time (s), from /clock."""
        return self.get_clock().now().nanoseconds * 1e-9

    def wait_until(self, predicate, timeout_wall: float, what: str, poll: float = 0.02) -> None:
        """Block until ``predicate()`` is true; RunnerError after ``timeout_wall`` wall seconds."""
        deadline = time.monotonic() + timeout_wall
        while not predicate():
            if time.monotonic() > deadline:
                raise RunnerError(f"timed out after {timeout_wall:.0f} s waiting for {what}")
            time.sleep(poll)

    def sleep_robot(self, seconds: float, on_tick=None, wall_timeout: float | None = None) -> None:
        """Wait ``seconds`` of robot time, calling ``on_tick(elapsed)`` about 10 times a second."""
        t0 = self.now()
        limit = wall_timeout if wall_timeout is not None else 60.0 + 20.0 * seconds
        deadline = time.monotonic() + limit
        while (elapsed := self.now() - t0) < seconds:
            if time.monotonic() > deadline:
                raise RunnerError(f"robot time advanced only {elapsed:.2f} of {seconds:.2f} s in "
                                  f"{limit:.0f} s of wall time: is the simulation running?")
            if on_tick:
                on_tick(elapsed)
            time.sleep(0.1)
        if on_tick:
            on_tick(seconds)

    # --- calls --------------------------------------------------------------------------------
    def call(self, srv_type, name: str, request, timeout: float = 120.0):
        """Blocking service call from the main thread (the executor thread delivers the answer).
        Clients are kept for the node's lifetime (destroying one with a task still in the
        executor makes rclpy complain at shutdown)."""
        client = self.clients_.get(name)
        if client is None:
            client = self.clients_[name] = self.create_client(srv_type, name,
                                                              callback_group=self.group)
        if not client.wait_for_service(timeout_sec=30.0):
            raise RunnerError(f"service {name} is not available")
        future = client.call_async(request)
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(timeout):
            raise RunnerError(f"service {name} did not answer within {timeout:.0f} s")
        return future.result()

    def trigger(self, name: str, timeout: float = 120.0):
        res = self.call(Trigger, name, Trigger.Request(), timeout)
        if not res.success:
            raise RunnerError(f"{name}: {res.message}")
        return res.message

    def enable(self, on: bool) -> None:
        res = self.call(SetBool, "enable", SetBool.Request(data=on))
        if not res.success:
            raise RunnerError(f"enable({on}): {res.message}")

    def identify(self, settle: float = 0.0, average: float = 0.0, timeout: float = 300.0):
        # zero-force reference, then P1's Exc.#1 and Exc.#2 (the identifier's default plan)
        req = Identify.Request(include_negatives=False, include_zero=True, settle_time=settle,
                               average_time=average)
        res = self.call(Identify, "identify", req, timeout)
        if not res.success:
            raise RunnerError(f"identify: {res.message}")
        return res.estimate

    def set_params(self, node: str, params: dict) -> None:
        req = SetParameters.Request(parameters=[Parameter(k, value=v).to_parameter_msg()
                                                for k, v in params.items()])
        res = self.call(SetParameters, f"{node}/set_parameters", req)
        bad = [r.reason for r in res.results if not r.successful]
        if bad:
            raise RunnerError(f"{node}: parameters refused: {'; '.join(bad)}")

    def apply_force(self, force_xy) -> None:
        msg = WrenchStamped()
        msg.header.frame_id = "base_link"
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.wrench.force.x, msg.wrench.force.y = (float(v) for v in force_xy)
        self.wrench_pub.publish(msg)

    def close(self) -> None:
        self.executor_.shutdown(timeout_sec=2.0)
        self.thread.join(timeout=2.0)
        self.destroy_node()
