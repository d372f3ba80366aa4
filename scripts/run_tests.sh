#!/usr/bin/env bash
# Set up .venv if needed, lint, run the test suite, then prove the colcon build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_env.sh
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
.venv/bin/ruff check --line-length 100 wavefoil_twin tests scripts launch
# two workers: the suite is CPU-bound and CI has two cores; graph tests each lock a DDS domain.
# worksteal: each worker starts on one contiguous half of the files (a module's shared runs and
# fixtures stay on one worker) and an idle worker takes half of the other's queue at the end
.venv/bin/python -m pytest -q -n "${WAVEFOIL_TEST_WORKERS:-2}" --dist worksteal --durations=25 \
  tests
bash scripts/colcon_check.sh
