#!/usr/bin/env bash
# Configures and builds Release into build/ (every executable lands in build/bin/). Extra arguments go
# to the configure step (e.g. -DFF_BUILD_UNIT_TESTS=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build -j"${FF_JOBS:-2}"
