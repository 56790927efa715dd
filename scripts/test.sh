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
# Two pytest-xdist workers by default (NSC_TEST_WORKERS=0: one process, no xdist). --dist loadfile
# keeps a file and its module-scoped graph on one worker; --no-loadscope-reorder keeps the order
# of conftest.py (end-to-end files first, pure-maths files last, so both workers end together).
# Two graphs at once on 2 cores is safe since lock-step waits out a starved controller
# (graphs.LOCKSTEP_TIMEOUT) and the graph tests assert no lock-step time-out happened.
# The runs of run_experiment.py in the tests are not CPU-pinned (--cpus off) unless a test asks:
# two graphs' chains under --cpus auto would share the same one CPU.
export NSC_CPUS="${NSC_CPUS:-off}"
python -m pytest -c "$ROOT/pytest.ini" -n "${NSC_TEST_WORKERS:-2}" --dist loadfile \
  --no-loadscope-reorder "$@"
