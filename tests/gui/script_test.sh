#!/bin/bash
# The scripted command line of formfind-gui: open, solve, screenshot, quit -> exit 0 and a PNG of
# the window; a project that cannot be solved -> exit non-zero with the reason on stderr.
# Usage: script_test.sh FORMFIND_GUI SOURCE_DIR [XVFB_RUN]
set -u
gui=$1; src=$2; xvfb=${3:-}
run() { if [ -n "$xvfb" ]; then "$xvfb" -a -s "-screen 0 1600x1000x24" "$gui" "$@"; else "$gui" "$@"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

run --open "$src/projects/dome/project.json" --run --screenshot "$tmp/shot.png" --quit > "$tmp/out.txt" 2> "$tmp/err.txt" \
  || { cat "$tmp/err.txt"; fail "solve + screenshot exited $?"; }
[ -s "$tmp/shot.png" ] || fail "no screenshot written"
head -c 8 "$tmp/shot.png" | od -An -c | grep -q 'P   N   G' || fail "screenshot is not a PNG"
grep -q "screenshot" "$tmp/out.txt" || fail "no screenshot line on stdout"

# An infeasible H (far below auto: the free cells would need more than the plan's area).
sed -e 's/"H": *"auto"/"H": 0.01/' "$src/projects/dome/project.json" > "$tmp/bad.json"
cp "$src/projects/dome/plan.obj" "$tmp/plan.obj"
grep -q '"H": 0.01' "$tmp/bad.json" || fail "could not make the infeasible project"
if run --open "$tmp/bad.json" --run --quit > "$tmp/out2.txt" 2> "$tmp/err2.txt"; then
  fail "an infeasible H exited 0"
fi
grep -q "formfind-gui: .*H" "$tmp/err2.txt" || { cat "$tmp/err2.txt"; fail "no message naming H on stderr"; }

# A missing project file.
if run --open "$tmp/missing.json" --run --quit > /dev/null 2> "$tmp/err3.txt"; then fail "a missing project exited 0"; fi
grep -q "formfind-gui:" "$tmp/err3.txt" || fail "no message for a missing project"
echo "script test passed"
