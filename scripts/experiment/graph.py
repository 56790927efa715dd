"""The experiment's node graph: which processes, with which parameters (kept in step with each
package's launch/ description). Pure orchestration through ``process_graph`` (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from nullspace_stiffness_controller.process_graph import ProcessGraph

READY = {
    "bag_recorder": r"recording to",
    "nullspace_controller": r"nullspace_controller ready",
    "stiffness_identifier": r"stiffness_identifier ready",
    "sim_bridge": r"sim_bridge ready",
}


@dataclass
class GraphOptions:
    """What the runner asks of the graph (SI units)."""
    case: int = 1
    objective: str = "offdiag"
    speed: float = 0.0           # bridge real_time_factor: 0 = lockstep as fast as possible
    gui: bool = False
    nullspace_speed: float = 0.05  # rad/s (P1: 0.01 rad per 0.2 s iteration)
    sensor_noise: float = 0.0    # m, Gaussian sigma of the emulated laser sensors
    stiffness_model: str = "paper"
    excitation: str = "exc1"
    gamma: float | None = None     # None = the controller's default (P1's always-active limit)
    identify_settle: float = 0.4   # s after each force change (the joint modes settle in ~0.2 s)
    identify_average: float = 0.3  # s of averaging per excitation (300 samples at 1 kHz)


def chatter_free_gamma(case: int, objective: str, speed_limit: float, rate: float = 1000.0,
                       fraction: float = 0.05) -> float:
    """Gradient gain γ of dq_N = −γ P ∇u (before P1's eq 13 limit) that ends the hard limit's
    chatter at the optimum.

    With γ → ∞ (P1) every cycle takes the full step dq_Nmax = speed_limit / rate (rad), so at the
    optimum of the one-dimensional self-motion the step reverses every cycle: a 500 Hz square
    wave of ±speed_limit in the velocity command. With γ = dq_Nmax / (fraction · |P∇u(q_in)|)
    the step is still the full P1 step until the projected gradient has fallen to ``fraction``
    of its value at q_in, then it shrinks with the gradient (a first-order approach, no
    reversals). Units: rad / (unit of u per rad).
    """
    import numpy as np

    from nullspace_stiffness_controller.core import p1
    from nullspace_stiffness_controller.core.objectives import make_objective

    model = p1.planar_model()
    q = p1.CASES[case].q_in
    u = make_objective(objective, model, p1.K_XD_P1, p1.K_Q_P1)
    g = model.nullspace_projector(q) @ u.gradient(q)
    return float(speed_limit / rate / (fraction * np.linalg.norm(g)))


def share(package: str, *parts: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(package), *parts)


def bridge_config(case: int) -> Path:
    name = "sia10f_planar.yaml" if case == 1 else f"sia10f_planar_case{case}.yaml"
    path = share("robot_sim_bridge", "config", name)
    if not path.exists():
        raise FileNotFoundError(f"no bridge configuration for CASE#{case}: {path}")
    return path


def start_recorder(graph: ProcessGraph, bag_dir: Path):
    return graph.start_node("stiffness_identification", "bag_recorder", name="bag_recorder",
                            params={"output": str(bag_dir)}, ready=READY["bag_recorder"],
                            timeout=60)


def start_controller(graph: ProcessGraph, opt: GraphOptions):
    params = {"use_sim_time": True, "objective": opt.objective,
              "max_nullspace_speed": opt.nullspace_speed, "stiffness_model": opt.stiffness_model}
    if opt.gamma is not None:
        params["gamma"] = float(opt.gamma)
    return graph.start_node(
        "nullspace_stiffness_controller", "nullspace_controller", name="nullspace_controller",
        params_file=share("nullspace_stiffness_controller", "config", "sia10f_planar.yaml"),
        params=params, ready=READY["nullspace_controller"], timeout=60)


def start_identifier(graph: ProcessGraph, opt: GraphOptions):
    return graph.start_node(
        "stiffness_identification", "stiffness_identifier", name="stiffness_identifier",
        params_file=share("stiffness_identification", "config", "identifier.yaml"),
        params={"use_sim_time": True, "settle_time": opt.identify_settle,
                "average_time": opt.identify_average},
        ready=READY["stiffness_identifier"], timeout=60)


def start_bridge(graph: ProcessGraph, opt: GraphOptions):
    # Always lock-stepped to the controller (deterministic: every command acts on the step it
    # answers); real_time_factor paces it (1 = real time, 0 = as fast as the graph can go).
    # The online (RLS) method pairs every displacement sample with the applied force: 1 kHz.
    params = {"real_time_factor": float(opt.speed), "lockstep": True, "publish_clock": True,
              "gui": opt.gui, "sensor_noise": opt.sensor_noise,
              "pose_rate": 1000.0 if opt.excitation == "rotating" else 100.0}
    return graph.start_node("robot_sim_bridge", "sim_bridge", name="sim_bridge",
                            params_file=bridge_config(opt.case), params=params,
                            ready=READY["sim_bridge"], timeout=60)
