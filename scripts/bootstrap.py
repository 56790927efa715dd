"""Self set-up for the project's scripts: run scripts/setup.sh, then re-exec inside scripts/env.sh.

A script calls ``bootstrap.ensure_environment()`` first thing (stdlib only, before importing rclpy
or the workspace): on a fresh machine it creates the .venv, installs the pinned wheels and builds
the workspace; afterwards the set-up is reused (a few seconds of checks).
"""
from __future__ import annotations

import os
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def ensure_environment() -> None:
    """Make sure this process runs with the built workspace sourced and DDS on loopback."""
    if os.environ.get("NSC_ENV_READY") == "1":
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        return
    subprocess.run([str(ROOT / "scripts" / "setup.sh")], check=True, stdout=sys.stderr)
    script = shlex.quote(str(Path(sys.argv[0]).resolve()))
    cmd = (f"source {shlex.quote(str(ROOT / 'scripts' / 'env.sh'))} && export NSC_ENV_READY=1 "
           f"&& exec python {script} {shlex.join(sys.argv[1:])}")
    sys.stdout.flush()
    os.execvp("bash", ["bash", "-c", cmd])
