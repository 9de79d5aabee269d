# Sourced by scripts/test.sh and scripts/reach.sh (not run on its own): installs the system
# packages, then picks the Python to install becca-cpp into and sets $PYTHON to it:
#
#   1. $PYTHON, if set: that interpreter as it is (you manage its environment);
#   2. the active virtual environment ($VIRTUAL_ENV), if there is one;
#   3. else the project environment .venv/ at the repository root, created with
#      `python3 -m venv .venv` when missing and reused afterwards.
#
# Installing into a venv works on every Debian / Ubuntu Python, also where pip refuses the
# system Python (PEP 668, "externally-managed-environment"). Afterwards: `. .venv/bin/activate`,
# then `becca ...`.
bash scripts/install-system-deps.sh
if [ -n "${PYTHON:-}" ]; then
  :
elif [ -n "${VIRTUAL_ENV:-}" ]; then
  PYTHON="$VIRTUAL_ENV/bin/python"
else
  if [ ! -x .venv/bin/python ]; then
    echo "Creating the project environment .venv/ (python3 -m venv, $(python3 --version 2>&1))"
    python3 -m venv .venv
  fi
  PYTHON="$PWD/.venv/bin/python"
fi
echo "Python: $PYTHON ($("$PYTHON" --version 2>&1))"
