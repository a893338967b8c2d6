#!/usr/bin/env bash
# Command 1: install the dependencies, build, and run the main job on a bundled project.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
bash scripts/main-job.sh
