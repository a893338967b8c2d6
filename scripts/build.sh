#!/usr/bin/env bash
# Configures and builds Release into build/ (every executable lands in build/bin/).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${FF_JOBS:-2}"
