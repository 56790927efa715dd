#!/usr/bin/env python3
"""The experiment's node graph without ros2 launch (PyPI-only machines): the same processes and
parameters as experiment.launch.py, started through process_graph on a private, loopback-only
ROS domain; Ctrl-C stops them all (the bag is finalised). Drive it with the services listed in
experiment.launch.py, or run the whole protocol with scripts/run_experiment.py.

    python experiment_graph.py [--case 1|2] [--objective offdiag|stiffness_error] [--speed 1.0]
"""
import argparse
import signal
import sys
from pathlib import Path

from nullspace_stiffness_controller.process_graph import ProcessGraph


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", type=int, choices=(1, 2), default=1)
    ap.add_argument("--objective", default="offdiag")
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--bag", type=Path, default=Path("experiment_bag"))
    ap.add_argument("--domain", type=int, default=None)
    args = ap.parse_args()
    # the runner's graph definition is the one source of truth: find the checkout's scripts/
    # (NSC_ROOT from scripts/env.sh, or this file's real location in the source tree)
    import os
    roots = [Path(os.environ["NSC_ROOT"])] if "NSC_ROOT" in os.environ else []
    roots += list(Path(__file__).resolve().parents)
    scripts = next((r / "scripts" for r in roots if (r / "scripts" / "experiment").is_dir()), None)
    if scripts is None:
        sys.exit("experiment_graph: source the checkout's scripts/env.sh first (NSC_ROOT)")
    sys.path.insert(0, str(scripts))
    from experiment import graph as g

    opt = g.GraphOptions(case=args.case, objective=args.objective, speed=args.speed)
    with ProcessGraph(domain_id=args.domain) as graph:
        print(f"ROS_DOMAIN_ID={graph.domain_id} (loopback only); logs in {graph.log_dir}")
        g.start_recorder(graph, args.bag)
        g.start_controller(graph, opt)
        g.start_identifier(graph, opt)
        g.start_bridge(graph, opt)
        print("graph ready; Ctrl-C stops it")
        try:
            signal.pause()
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
