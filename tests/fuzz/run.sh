#!/usr/bin/env bash
# Fuzzes the library and engine file parsers (tests/fuzz/fuzz_persistence.cpp) and the C++
# agent file reader (tests/fuzz/fuzz_native_agent_file.cpp) under
# AddressSanitizer + UndefinedBehaviorSanitizer, and the agent file's Python parser
# (tests/fuzz/fuzz_agent_file.py, atheris, on bytes; tests/fuzz/fuzz_agent_structure.py,
# atheris, on the decoded description; PYTHON names the interpreter with becca_cpp
# installed), for a bounded number of cases:
#   bash tests/fuzz/run.sh [CASES] [SEED]        (defaults: 20000 cases, seed 1)
# The standalone driver (any compiler) mutates the corpus in tests/fuzz/corpus/ with a
# CRC-recomputing mutator. If clang++ is installed, the same target is also built with
# libFuzzer (coverage-guided, with the CRC-fixing custom mutator) and run for CASES runs on a
# scratch copy of the corpus. Exits non-zero on any crash, sanitizer report or violated property.
set -euo pipefail
cd "$(dirname "$0")/../.."
CASES=${1:-20000}
SEED=${2:-1}
JOBS=${JOBS:-$(nproc)}

# BUILD_DIR: a sanitizer build to reuse (CI passes its ASan/UBSan build, build/asan).
BUILD_DIR=${BUILD_DIR:-build/fuzz}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBECCA_SANITIZERS="address;undefined" \
  -DBECCA_BUILD_TESTS=ON -DBECCA_BUILD_BENCHMARKS=OFF -DBECCA_INSTALL=OFF > /dev/null
cmake --build "$BUILD_DIR" -j "$JOBS" --target fuzz_persistence fuzz_native_agent_file
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "./$BUILD_DIR/tests/cpp/fuzz_persistence" tests/fuzz/corpus "$CASES" "$SEED"
# The C++ agent file reader (agent_file.hpp, version 2), on tests/fuzz/corpus_native_agent/
# (written by `fuzz_native_agent_file --make-corpus DIR`). Each loaded case also steps the agent,
# so a tenth of CASES.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "./$BUILD_DIR/tests/cpp/fuzz_native_agent_file" tests/fuzz/corpus_native_agent "$((CASES / 10))" "$SEED"

# The agent file (Python: the container, its JSON description, the engine inside) with atheris,
# on a scratch copy of its corpus (libFuzzer adds what it finds to the corpus directory).
PYTHON=${PYTHON:-python3}
scratch=$(mktemp -d)
cp tests/fuzz/corpus_agent/* "$scratch"
"$PYTHON" tests/fuzz/fuzz_agent_file.py -runs="$CASES" -seed="$SEED" -max_len=65536 "$scratch"
rm -rf "$scratch"

# The agent file, structure-aware (tests/fuzz/fuzz_agent_structure.py): decoded descriptions of
# six agents mutated field by field, packed with valid checksums, then loaded, stepped 50 times
# and saved and loaded again. Slower per case (each loads and steps an agent): a tenth of CASES
# unless STRUCTURE_CASES says otherwise.
# Its findings (crash-*, slow-unit-*: inputs, i.e. lists of mutation choices) go to build/.
STRUCTURE_CASES=${STRUCTURE_CASES:-$((CASES / 10))}
mkdir -p build/fuzz-artifacts
"$PYTHON" tests/fuzz/fuzz_agent_structure.py -runs="$STRUCTURE_CASES" -seed="$SEED" -max_len=512 -len_control=0 \
  -artifact_prefix=build/fuzz-artifacts/

if command -v clang++ > /dev/null; then
  out=build/fuzz-libfuzzer
  mkdir -p "$out"
  clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -DBECCA_FUZZ_LIBFUZZER \
    -Icpp/include tests/fuzz/fuzz_persistence.cpp cpp/src/core/checksum.cpp -o "$out/fuzz_persistence"
  scratch=$(mktemp -d)
  cp tests/fuzz/corpus/* "$scratch"
  ASAN_OPTIONS=detect_leaks=1 "$out/fuzz_persistence" -runs="$CASES" -seed="$SEED" -max_len=65536 "$scratch"
  rm -rf "$scratch"
else
  echo "fuzz: clang++ not found; the libFuzzer build is skipped (the standalone run above covers CI)"
fi
