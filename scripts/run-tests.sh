#!/usr/bin/env bash
# The README's second command: install what is missing, build, run the whole test suite
# (unit tests, the installed-package consumer tests, the examples, the CLI end to end, the
# Python module under pytest, and MPI sweeps under mpirun when MPI is present).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
