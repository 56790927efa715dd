#!/usr/bin/env bash
# The test command: sets up when needed, then runs every package's tests with pytest
# (pure-maths tests and ROS integration tests that start real node processes).
# Extra arguments go to pytest, e.g. scripts/test.sh -k bridge -x
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
"$ROOT/scripts/setup.sh"
cd "$ROOT"
set +u; source scripts/env.sh; set -u
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export MPLBACKEND=Agg
python -m pytest -c "$ROOT/pytest.ini" "$@"
