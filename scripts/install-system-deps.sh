#!/usr/bin/env bash
# Installs the Debian / Ubuntu packages becca-cpp builds against, if any is missing. Safe to
# rerun. Besides the C++ libraries: a compiler and cmake (for the C++ tests), and what a
# virtual environment needs on Debian's own Python (python3-venv for `python3 -m venv`,
# python3-dev for the headers the compiled module is built against).
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev libode-dev libgtest-dev python3-venv python3-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "Installing Debian packages: ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
