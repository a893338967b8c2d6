#!/usr/bin/env bash
# formfind mesh-plan: meshes an outline with holes, reports the minimum angle, and fails clearly
# (non-zero exit, one-line message, no output written) on bad outlines.
set -u
FF="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Success: square with a square hole.
echo '{"outer": [[0,0],[10,0],[10,10],[0,10]], "holes": [[[3,3],[7,3],[7,7],[3,7]]]}' > "$T/court.json"
out="$("$FF" mesh-plan "$T/court.json" -o "$T/court.obj" --max-edge 0.5)" || fail "mesh-plan failed: $out"
echo "$out"
[[ -s "$T/court.obj" ]] || fail "no mesh written"
angle="$(echo "$out" | sed -n 's/.*min angle \([0-9.]*\) deg.*/\1/p')"
[[ -n "$angle" ]] || fail "no min angle in the output"
awk -v a="$angle" 'BEGIN { exit !(a >= 25) }' || fail "min angle $angle < 25"
echo "$out" | grep -q "area 84 (outline 84)" || fail "area is not 100 - 16"
nv="$(grep -c '^v ' "$T/court.obj")"
nf="$(grep -c '^f ' "$T/court.obj")"
[[ "$nv" -gt 100 && "$nf" -gt 100 ]] || fail "mesh too small: $nv vertices, $nf faces"

# The bundled outline project's outline meshes too.
"$FF" mesh-plan "$SRC/projects/outline/outline.json" -o "$T/outline.ply" --max-edge 0.5 > /dev/null || fail "bundled outline"

# Errors: each exits non-zero with a message naming the problem, and leaves an earlier file untouched.
echo "keep" > "$T/keep.obj"
expect_error() {  # expect_error NEEDLE ARGS...
  local needle="$1"; shift
  local msg
  if msg="$("$FF" mesh-plan "$@" -o "$T/keep.obj" 2>&1)"; then fail "succeeded: $*"; fi
  echo "$msg" | grep -qF -- "$needle" || fail "expected '$needle' for $*, got: $msg"
  [[ "$(cat "$T/keep.obj")" == "keep" ]] || fail "earlier output changed by a failed run: $*"
  echo "ok: $msg"
}
echo '{"outer": [[0,0],[1,0],[0,1],[1,1]]}' > "$T/bow.json"
expect_error "segment 1 (points 1-2" "$T/bow.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0]]}' > "$T/two.json"
expect_error "outer has 2 points" "$T/two.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[1,1],[0,1]], "holes": [[[2,2],[3,2],[3,3]]]}' > "$T/outside.json"
expect_error "hole 0 is outside the outer polygon" "$T/outside.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[1,1],[0,1]], "holes": [[[0.2,0.2],[0.8,0.2],[0.2,0.8],[0.8,0.8]]]}' > "$T/holebow.json"
expect_error "hole 0 is self-intersecting" "$T/holebow.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[2,0]]}' > "$T/flat.json"
expect_error "folds back" "$T/flat.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[1,1]' > "$T/broken.json"
expect_error "not valid JSON" "$T/broken.json" --max-edge 0.1
expect_error "does not exist" "$T/nothing.json" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[1,1]]}' > "$T/tri.txt"
expect_error "unknown extension" "$T/tri.txt" --max-edge 0.1
echo '{"outer": [[0,0],[1,0],[1,1]]}' > "$T/tri.json"
expect_error "would give about" "$T/tri.json" --max-edge 1e-5
expect_error "must be a positive length" "$T/tri.json" --max-edge -1
printf '0\nSECTION\n2\nENTITIES\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n0\nENDSEC\n0\nEOF\n' > "$T/lines.dxf"
expect_error "no closed LWPOLYLINE/POLYLINE or CIRCLE" "$T/lines.dxf" --max-edge 0.1
# --sag: the outline is meshed with its free edges arched between its corners, exactly as a project
# on the corners with "free_edges": {"sag": ...} meshes it (projects/cross_vault).
out="$("$FF" mesh-plan "$SRC/projects/cross_vault/outline.json" -o "$T/arched.obj" --max-edge 0.35 --sag 0.1)" \
  || fail "mesh-plan --sag failed: $out"
echo "$out"
echo "$out" | grep -q "4 free edges arched by sag 0.1" || fail "not 4 arched free edges: $out"
area="$(echo "$out" | sed -n 's/.*area \([0-9.]*\) (outline.*/\1/p')"
awk -v a="$area" 'BEGIN { exit !(a > 70 && a < 77) }' || fail "arched area $area is not 100 - 4 arc segments (~73.4)"
"$FF" solve "$SRC/projects/cross_vault/project.json" -o "$T/vault" -q > /dev/null 2>&1 || fail "solve cross_vault"
# Same plan vertices in the same order (x, y of shell.obj = the plan's).
paste -d' ' <(grep '^v ' "$T/arched.obj") <(grep '^v ' "$T/vault/shell.obj") | awk '
  { n++; if ($2 - $6 > 1e-12 || $6 - $2 > 1e-12 || $3 - $7 > 1e-12 || $7 - $3 > 1e-12) bad++ }
  END { if (n < 1000 || bad) { print "plans differ: " n " vertices, " bad " moved"; exit 1 } }' \
  || fail "mesh-plan --sag is not the plan of projects/cross_vault"
[[ "$(grep -c '^v ' "$T/arched.obj")" == "$(grep -c '^v ' "$T/vault/shell.obj")" ]] || fail "vertex counts differ"
for s in 0 0.5 -0.1 0.7; do
  expect_error "--sag $s must be in (0, 0.5)" "$SRC/projects/cross_vault/outline.json" --max-edge 0.35 --sag "$s"
done
expect_error "--sag: the outline has no two corners" "$SRC/projects/oculus/outline.json" --max-edge 0.35 --sag 0.1
echo "mesh_plan_cli: all checks passed"
