#!/usr/bin/env python3
"""Start sim_bridge with P1's planar set-up on a private loopback DDS domain (no launch_ros).

    source scripts/env.sh
    python ros2_ws/src/robot_sim_bridge/launch/run_sim_bridge.py [--case 2] [--rtf 0] [--gui]
        [--domain 42] [--lockstep]

Runs until Ctrl-C; prints the domain id and the log path. Other nodes join with
ROS_DOMAIN_ID=<that id> ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
"""
import argparse
import signal
import time
from pathlib import Path

from nullspace_stiffness_controller.process_graph import ProcessGraph


def config_path(case: int) -> Path:
    name = "sia10f_planar.yaml" if case == 1 else "sia10f_planar_case2.yaml"
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("robot_sim_bridge")) / "config" / name
    except Exception:  # noqa: BLE001 - not installed: the source tree
        return Path(__file__).resolve().parents[1] / "config" / name


def main() -> None:
    parser = argparse.ArgumentParser(description="start sim_bridge (P1 planar set-up)")
    parser.add_argument("--case", type=int, choices=(1, 2), default=1)
    parser.add_argument("--rtf", type=float, default=1.0, help="real_time_factor (0 = free)")
    parser.add_argument("--lockstep", action="store_true")
    parser.add_argument("--gui", action="store_true")
    parser.add_argument("--domain", type=int, default=None)
    args = parser.parse_args()
    params = {"real_time_factor": args.rtf, "lockstep": args.lockstep, "gui": args.gui}
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # kill = Ctrl-C: clean stop
    signal.signal(signal.SIGINT, signal.default_int_handler)  # also when started in background
    with ProcessGraph(domain_id=args.domain) as graph:
        proc = graph.start_node("robot_sim_bridge", "sim_bridge", params=params,
                                params_file=config_path(args.case), ready="sim_bridge ready",
                                timeout=60.0)
        print(f"sim_bridge running: ROS_DOMAIN_ID={graph.domain_id}, log {proc.log_path}")
        try:
            while proc.alive:
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass
        print(proc.log_tail(5))


if __name__ == "__main__":
    main()
