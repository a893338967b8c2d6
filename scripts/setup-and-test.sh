#!/usr/bin/env bash
# Command 2: install the dependencies, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"${FF_JOBS:-2}" --timeout 900
