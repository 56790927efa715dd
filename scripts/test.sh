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
# One process by default. NSC_TEST_WORKERS=2 runs two pytest-xdist workers (--dist loadfile: a
# file and its module-scoped graph stay on one worker): 5.3-5.7 min instead of ~7 min here, but
# two lock-stepped graphs on 2 cores still starve the identifier in two tests (online RLS,
# bag replay), so CI keeps one worker until those are load-proof.
python -m pytest -c "$ROOT/pytest.ini" -n "${NSC_TEST_WORKERS:-0}" --dist loadfile "$@"
