#!/usr/bin/env bash
# Command 2: install the dependencies, build, and run the whole test suite.
# Two build trees, each file compiled once per tree:
#   build/           Release (g++): the product, every test (unit, CLI end to end, GUI under xvfb, Python);
#   build-sanitize/  clang with AddressSanitizer + UBSan: the unit tests again, and the libFuzzer targets
#                    replaying their committed corpora and regression inputs (deterministic: every input
#                    once; exploration is scripts/fuzz-explore.sh). One compilation serves both.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FF_JOBS:-2}
bash scripts/install-deps.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$jobs" --timeout 900)

cmake -S . -B build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DFF_SANITIZE=ON -DFF_BUILD_FUZZERS=ON \
  -DFF_BUILD_GUI=OFF -DFF_BUILD_BENCH=OFF -DFF_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build-sanitize -j"$jobs" --target solver_tests formfinding_tests formfind fuzzers
cd build-sanitize
# LeakSanitizer needs ptrace-like access (fails under some container seccomp profiles); it works here.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# OpenCASCADE's never-freed singletons are suppressed (tests/lsan.supp); leaks in our code still fail.
export LSAN_OPTIONS="suppressions=$(cd .. && pwd)/tests/lsan.supp:print_suppressions=0"
# Unit tests and fuzz replay (the CLI scripts, the layering check and the GUI ran in the Release build).
ctest --output-on-failure -j"$jobs" --timeout 1800 -E '^(cli\.|layers$)'
