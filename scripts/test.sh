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
# Two pytest workers by default (pytest-xdist): the graph tests mostly wait on lock-step
# round trips between node processes, so two graphs share the 2 cores well; --dist loadfile keeps
# each test file (and its module-scoped graph) on one worker. NSC_TEST_WORKERS=0 runs everything
# in one process (a later `-n N` among the arguments also wins).
python -m pytest -c "$ROOT/pytest.ini" -n "${NSC_TEST_WORKERS:-2}" --dist loadfile "$@"
