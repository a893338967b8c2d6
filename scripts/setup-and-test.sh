#!/usr/bin/env bash
# Command 2: install the dependencies, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"${FF_JOBS:-2}" --timeout 900

# Sanitizer step (issue 8): the unit tests and formfind under AddressSanitizer + UBSan.
# RelWithDebInfo (-O2 -g): readable reports at a speed that keeps CI within its 45 minutes.
cd ..
cmake -S . -B build-asan -DFF_SANITIZE=ON -DFF_BUILD_GUI=OFF -DFF_BUILD_BENCH=OFF -DFF_BUILD_PYTHON=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build-asan -j"${FF_JOBS:-2}" --target solver_tests formfinding_tests formfind
cd build-asan
# LeakSanitizer needs ptrace-like access (fails under some container seccomp profiles); it works here.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# OpenCASCADE's never-freed singletons are suppressed (tests/lsan.supp); leaks in our code still fail.
export LSAN_OPTIONS="suppressions=$(cd .. && pwd)/tests/lsan.supp:print_suppressions=0"
ctest --output-on-failure -j"${FF_JOBS:-2}" --timeout 1800 -E '^cli\.'  # unit tests only (the CLI scripts ran above)

# Fuzz step (issue 8): every libFuzzer target (clang; fuzz/CMakeLists.txt) runs FF_FUZZ_SECONDS (20 s)
# on its seed corpus and regression inputs; a crash, leak, sanitizer report or timeout fails CI.
cd ..
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DFF_BUILD_FUZZERS=ON -DFF_SANITIZE=ON \
  -DFF_BUILD_GUI=OFF -DFF_BUILD_BENCH=OFF -DFF_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build-fuzz -j"${FF_JOBS:-2}" --target fuzzers
cd build-fuzz
ctest --output-on-failure -L fuzz
