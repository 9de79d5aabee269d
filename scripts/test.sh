#!/usr/bin/env bash
# Installs everything the tests need (system packages included), builds, and runs the C++
# tests (ctest) and the Python tests (pytest). Safe to rerun.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
JOBS=${JOBS:-$(nproc)}
bash scripts/install-system-deps.sh

# C++ library and its GoogleTest tests.
cmake -S . -B build/cpp -DCMAKE_BUILD_TYPE=Release -DBECCA_BUILD_TESTS=ON -DBECCA_BUILD_BENCHMARKS=ON
cmake --build build/cpp -j "$JOBS"
ctest --test-dir build/cpp --output-on-failure -j "$JOBS"

# Python package (compiled module included) and its tests.
"$PYTHON" -m pip install --quiet ".[test]"
"$PYTHON" -m pytest -q "$@"
