#!/usr/bin/env bash
# The main job: solve the bundled dome, then export the shell to STEP for CAD.
set -euo pipefail
cd "$(dirname "$0")/.."
FF=build/bin/formfind
"$FF" solve projects/dome/project.json -o out/dome
"$FF" export out/dome --format step -o out/dome/shell.step
echo "results in out/dome/: shell.obj vertices.csv edges.csv report.json shell.step"
