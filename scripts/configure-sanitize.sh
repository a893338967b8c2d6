#!/usr/bin/env bash
# Configures build-sanitize/ (or the folder given first; further arguments go to cmake, e.g. a compiler
# launcher): clang with AddressSanitizer + UBSan, the unit tests and the libFuzzer targets (the test
# command's second tree; scripts/fuzz-explore.sh builds its targets here).
# -O2 with line tables only: sanitizer reports name file and line; full debug info would double the link time.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B "${1:-build-sanitize}" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DFF_SANITIZE=ON -DFF_BUILD_FUZZERS=ON -DFF_BUILD_GUI=OFF -DFF_BUILD_BENCH=OFF -DFF_BUILD_PYTHON=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG" "${@:2}"
