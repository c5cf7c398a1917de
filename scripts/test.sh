#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
# Two test programs run at once on two cores: each gets one OpenMP thread by default (the
# thread-determinism tests set their own counts), and idle threads sleep rather than spin, so
# programs do not slow each other down by oversubscription.
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ctest --test-dir build --output-on-failure -j2 "$@"
