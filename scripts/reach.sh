#!/usr/bin/env bash
# The main job: install becca-cpp (system packages and the project environment .venv/
# included, see scripts/python-env.sh) and run the paper's reaching experiment with its
# defaults. Extra arguments go to `becca reach` (see `becca reach --help`); e.g. a second run
# into the same folder needs `--force` (or `--out another-folder`).
set -euo pipefail
cd "$(dirname "$0")/.."
# An output folder in use is refused first, before anything is installed.
"${PYTHON:-python3}" scripts/check_output_folder.py "$@"
. scripts/python-env.sh
. scripts/install-package.sh
install_becca lab   # skipped when the installed package is up to date
"$PYTHON" -m becca_cpp reach "$@"
