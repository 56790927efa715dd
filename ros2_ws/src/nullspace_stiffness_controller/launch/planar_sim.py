#!/usr/bin/env python3
"""P1's planar set-up without ros2 launch: bridge + controller through process_graph.

    source scripts/env.sh
    python ros2_ws/src/nullspace_stiffness_controller/launch/planar_sim.py [--lockstep]
        [--real-time-factor 1.0] [--max-nullspace-speed 0.05] [--domain-id N] [--duration S]

Real time (default): the bridge runs at 1 kHz wall clock and the controller owns a 1 kHz loop
thread. --lockstep: the bridge runs as fast as possible and waits for each command (the
controller then uses sim time and answers every joint_states). The logs' directory is printed;
Ctrl-C (or --duration) stops both processes.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

from ament_index_python.packages import get_package_share_directory

from nullspace_stiffness_controller.process_graph import ProcessGraph


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lockstep", action="store_true")
    ap.add_argument("--real-time-factor", type=float, default=None)
    ap.add_argument("--max-nullspace-speed", type=float, default=None, help="rad/s")
    ap.add_argument("--domain-id", type=int, default=None,
                    help="ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID, else a private one)")
    ap.add_argument("--duration", type=float, default=None, help="stop after this many s")
    args = ap.parse_args()
    rtf = args.real_time_factor if args.real_time_factor is not None else (
        0.0 if args.lockstep else 1.0)
    sim_time = args.lockstep or rtf != 1.0
    domain = args.domain_id if args.domain_id is not None else (
        int(os.environ["ROS_DOMAIN_ID"]) if "ROS_DOMAIN_ID" in os.environ else None)
    ctl_params = {"use_sim_time": sim_time}
    if args.max_nullspace_speed is not None:
        ctl_params["max_nullspace_speed"] = args.max_nullspace_speed
    share = get_package_share_directory
    with ProcessGraph(domain_id=domain) as g:
        print(f"ROS_DOMAIN_ID={g.domain_id}, logs in {g.log_dir}", flush=True)
        g.start_node("robot_sim_bridge", "sim_bridge", name="sim_bridge",
                     params_file=f"{share('robot_sim_bridge')}/config/sia10f_planar.yaml",
                     params={"real_time_factor": rtf, "lockstep": args.lockstep},
                     ready="sim_bridge ready", timeout=60)
        ctl = g.start_node("nullspace_stiffness_controller", "nullspace_controller",
                           name="nullspace_controller", params=ctl_params,
                           params_file=f"{share('nullspace_stiffness_controller')}/config/"
                                       "sia10f_planar.yaml",
                           ready="nullspace_controller ready", timeout=60)
        print(ctl.wait_for(r"started at[^\n]*", 60).group(0), flush=True)
        deadline = time.monotonic() + args.duration if args.duration else None
        try:
            while deadline is None or time.monotonic() < deadline:
                if g.dead():
                    print(f"{[p.name for p in g.dead()]} exited; log tail:\n"
                          f"{g.dead()[0].log_tail()}", file=sys.stderr)
                    return 1
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
