# Sourced by scripts/reach.sh and scripts/test.sh after scripts/python-env.sh (which sets
# $PYTHON): `install_becca EXTRAS` pip-installs becca-cpp from this checkout with the extras
# EXTRAS (comma-separated, e.g. "lab" or "test,lab,gym"), unless the installed package is up
# to date: built from the same sources, with those extras, by an earlier call. That is kept
# in a stamp file in the environment ($PREFIX/.becca-cpp-install-stamp): the hash of the
# sources the wheel is built from (pyproject.toml, CMakeLists.txt, cmake/, cpp/, python/),
# then the extras installed with it. A build that does run reuses scikit-build-core's build
# folder (build/{wheel_tag}, pyproject.toml) with the same tools, so only what changed is
# compiled again.
becca_source_hash() {
  find pyproject.toml CMakeLists.txt cmake cpp python -type f ! -path '*/__pycache__/*' ! -name '*.pyc' \
    ! -name '*.so' ! -path '*.egg-info/*' -print0 | LC_ALL=C sort -z | xargs -0 sha256sum | sha256sum | cut -d' ' -f1
}

install_becca() {
  local extras="$1" stamp_file hash wanted missing=""
  stamp_file="$("$PYTHON" -c 'import sys; print(sys.prefix)')/.becca-cpp-install-stamp"
  hash=$(becca_source_hash)
  if [ -f "$stamp_file" ] && [ "$(head -n 1 "$stamp_file")" = "$hash" ] \
      && (cd / && "$PYTHON" -c "import becca_cpp._core" 2>/dev/null); then
    for wanted in ${extras//,/ }; do
      grep -qx "$wanted" <(tail -n +2 "$stamp_file") || missing="$missing $wanted"
    done
    if [ -z "$missing" ]; then
      echo "becca-cpp is installed and up to date (the sources and extras of the last install); no pip install"
      return 0
    fi
  else
    rm -f "$stamp_file"
  fi
  echo "Installing becca-cpp from this checkout: pip install \".[$extras]\" (the first build compiles the C++ core; a later one what changed)"
  # The build requirements (pyproject.toml [build-system]) in the environment itself and no
  # build isolation: the compiler then sees the same pybind11 and ninja paths on every build,
  # so a rebuild compiles only what changed (an isolated build's fresh temporary paths made
  # it compile the bindings again each time).
  "$PYTHON" -m pip install --quiet "scikit-build-core>=0.10" "pybind11>=3.0" ninja
  "$PYTHON" -m pip install --quiet --no-build-isolation ".[$extras]"
  { if [ -f "$stamp_file" ]; then cat "$stamp_file"; else echo "$hash"; fi; echo "${extras//,/$'\n'}"; } \
    > "$stamp_file.new"
  mv "$stamp_file.new" "$stamp_file"
}
