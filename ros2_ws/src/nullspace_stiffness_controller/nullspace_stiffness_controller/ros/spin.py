"""The nodes' process main: rclpy up, one node spun on a SingleThreadedExecutor, clean stop.

Exit codes: 0 after Ctrl-C or an external shutdown (also when the executor meets the context
already shut down by the signal handler), 2 when the node refuses to start
(SystemExit from its constructor: invalid parameters, its reason on stderr).
The GIL switch interval is set to 0.2 ms (default 5 ms): a node's own loop thread must get the
interpreter back within ~0.2 ms when it wakes while the executor thread runs a callback.
"""
from __future__ import annotations

import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


def spin_node(make_node, args=None) -> int:
    """rclpy.init(args), make_node(), spin it; node.shutdown() and destroy_node() at the end."""
    sys.setswitchinterval(2e-4)
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # rclpy's SIGINT handler shuts the context down; a wait set the executor builds after
        # that raises RCLError ("the given context is not valid"): a stop, not a failure
        if rclpy.ok():
            raise
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.shutdown()
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
