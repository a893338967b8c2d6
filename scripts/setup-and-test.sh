#!/usr/bin/env bash
# Command 2: install the dependencies, build, and run the whole test suite. Every test runs once,
# in one of two build trees, and no file is compiled for a tree that does not need it:
#   build/           Release (g++): the product (formfind, formfind-gui, the Python module, the benchmarks)
#                    and its end-to-end tests: the CLI scripts, the GUI under xvfb, Python (Dask), the
#                    layering and function-length checks;
#   build-sanitize/  clang with AddressSanitizer + UBSan: the unit tests (solver_tests, formfinding_tests,
#                    the real Slurm runs among them) and the libFuzzer targets replaying their committed
#                    corpora and regression inputs (deterministic: every input once; exploration is
#                    scripts/fuzz-explore.sh). The library is compiled once in this tree for both.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FF_JOBS:-2}
bash scripts/install-deps.sh
bash scripts/build.sh -DFF_BUILD_UNIT_TESTS=OFF
(cd build && ctest --output-on-failure -j"$jobs" --timeout 900)

bash scripts/configure-sanitize.sh build-sanitize
cmake --build build-sanitize -j"$jobs" --target solver_tests formfinding_tests formfind fuzzers
cd build-sanitize
# LeakSanitizer needs ptrace-like access (fails under some container seccomp profiles); it works here.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# OpenCASCADE's never-freed singletons are suppressed (tests/lsan.supp); leaks in our code still fail.
export LSAN_OPTIONS="suppressions=$(cd .. && pwd)/tests/lsan.supp:print_suppressions=0"
# The unit tests and the fuzz replay (the CLI scripts and the source checks ran in the Release tree).
ctest --output-on-failure -j"$jobs" --timeout 1800 -E '^(cli\.|layers$|function_length)'
