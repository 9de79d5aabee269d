#!/usr/bin/env bash
# Installs everything the tests need (system packages and the project environment .venv/
# included, see scripts/python-env.sh), builds, and runs the C++ tests (ctest) and the
# Python tests (pytest). Safe to rerun. Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
. scripts/python-env.sh

# C++ library and its GoogleTest tests.
cmake -S . -B build/cpp -DCMAKE_BUILD_TYPE=Release -DBECCA_BUILD_TESTS=ON -DBECCA_BUILD_BENCHMARKS=ON
cmake --build build/cpp -j "$JOBS"
ctest --test-dir build/cpp --output-on-failure -j "$JOBS"

# Python package (compiled module included) and its tests.
# BECCA_EXTRAS (e.g. "gym,typing") adds optional extras, so the tests that need them run
# instead of being skipped; CI sets it.
. scripts/install-package.sh
install_becca "test,lab${BECCA_EXTRAS:+,$BECCA_EXTRAS}"   # skipped when the installed package is up to date
"$PYTHON" -m pytest -q "$@"
