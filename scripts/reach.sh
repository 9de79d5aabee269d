#!/usr/bin/env bash
# The main job: install becca-cpp (system packages included) and run the paper's reaching
# experiment with its defaults. Extra arguments go to `becca reach` (see `becca reach --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
bash scripts/install-system-deps.sh
"$PYTHON" -m pip install --quiet .
"$PYTHON" -m becca_cpp reach "$@"
