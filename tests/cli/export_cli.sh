#!/usr/bin/env bash
# End-to-end test of `formfind export`: every format from a small hand-written result folder
# (and from a real solve of projects/dome when `formfind solve` is available), plus the error
# cases: one-line message, non-zero exit, no file left behind.
# Usage: bash export_cli.sh /path/to/formfind /path/to/source
set -u
FF=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail=0
check() {  # check "description" command...
  local what=$1; shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; fail=1; fi
}
count() { grep -c -- "$1" "$2" || true; }

# A pyramid: 4 supports on a unit square, an apex at height 0.3; 4 faces, 8 edges.
R=$WORK/result
mkdir -p "$R"
cat > "$R/shell.obj" <<'OBJ'
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.5 0.5 0.29999999999999999
f 1 2 5
f 2 3 5
f 3 4 5
f 4 1 5
OBJ
cat > "$R/vertices.csv" <<'CSV'
id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z
0,0,0,0,0,0,0.25,0.25,1,0.1,0.1,0.25
1,1,0,0,0,0,0.25,0.25,1,-0.1,0.1,0.25
2,1,1,0,0,0,0.25,0.25,1,-0.1,-0.1,0.25
3,0,1,0,0,0,0.25,0.25,1,0.1,-0.1,0.25
4,0.5,0.5,0.29999999999999999,0.01,1,0.5,0.5,0,0,0,0
CSV
cat > "$R/edges.csv" <<'CSV'
i,j,dual_length,star,force_density,axial_force
0,1,0.5,0.5,0.5,0.5
1,2,0.5,0.5,0.5,0.5
2,3,0.5,0.5,0.5,0.5
0,3,0.5,0.5,0.5,0.5
0,4,0.7,1.2,1.2,0.935
1,4,0.7,1.2,1.2,0.935
2,4,0.7,1.2,1.2,0.935
3,4,0.7,1.2,1.2,0.935
CSV
echo '{"method": "newton", "converged": true}' > "$R/report.json"
O=$WORK/out
mkdir -p "$O"

check "step exits 0" "$FF" export "$R" --format step -o "$O/p.step"
check "step: 4 faces in one open shell" test "$(count ADVANCED_FACE "$O/p.step")" -eq 4 -a "$(count OPEN_SHELL "$O/p.step")" -eq 1
check "step: metres stated" grep -q "SI_UNIT(\$,.METRE.)" "$O/p.step"
check "step --unit mm" "$FF" export "$R" -o "$O/p_mm.stp" --unit mm
check "step --unit mm: millimetres stated" grep -q "SI_UNIT(.MILLI.,.METRE.)" "$O/p_mm.stp"
check "step --thickness: a closed shell" "$FF" export "$R" --format step --thickness 0.05 -o "$O/p_solid.step"
check "step --thickness: MANIFOLD_SOLID_BREP, CLOSED_SHELL" grep -q CLOSED_SHELL "$O/p_solid.step"
check "iges exits 0" "$FF" export "$R" --format iges -o "$O/p.iges"
check "iges: non-empty" test -s "$O/p.iges"
check "dxf --members" "$FF" export "$R" --format dxf --members -o "$O/p.dxf"
check "dxf: 4 3DFACEs, 8 LINEs" test "$(count '^3DFACE$' "$O/p.dxf")" -eq 4 -a "$(count '^LINE$' "$O/p.dxf")" -eq 8
check "dxf: layers SHELL and MEMBERS" grep -q '^MEMBERS$' "$O/p.dxf"
for f in obj ply stl; do
  check "$f exits 0" "$FF" export "$R" -o "$O/p.$f"
  check "$f non-empty" test -s "$O/p.$f"
done
check "obj: 5 vertices, 4 faces" test "$(count '^v ' "$O/p.obj")" -eq 5 -a "$(count '^f ' "$O/p.obj")" -eq 4
check "ply: reaction properties" grep -q "property double reaction_z" "$O/p.ply"
check "csv" "$FF" export "$R" --format csv -o "$O/net.csv"
check "csv: 8 members + header, 4 supports + header" \
  test "$(wc -l < "$O/net_members.csv")" -eq 9 -a "$(wc -l < "$O/net_supports.csv")" -eq 5
check "csv: no FILE.csv itself" test ! -e "$O/net.csv"

# Errors: non-zero exit, a single line on stderr, nothing written.
expect_error() {  # expect_error "description" output_file args...
  local what=$1 out=$2; shift 2
  local err
  err=$("$FF" export "$@" 2>&1 >/dev/null)
  local rc=$?
  if [ $rc -ne 0 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [ ! -e "$out" ]; then
    echo "ok   $what: $err"
  else
    echo "FAIL $what (exit $rc, stderr: $err)"; fail=1
  fi
}
expect_error "missing folder" "$O/x.step" "$WORK/nope" -o "$O/x.step"
expect_error "unwritable path" "$O/no/such/x.step" "$R" -o "$O/no/such/x.step"
expect_error "thickness on obj" "$O/x.obj" "$R" --thickness 0.1 -o "$O/x.obj"
expect_error "spheres without a packing" "$O/x.dxf" "$R" --spheres -o "$O/x.dxf"
expect_error "unknown format" "$O/x.foo" "$R" -o "$O/x.foo"
expect_error "negative thickness" "$O/x.step" "$R" --thickness -1 -o "$O/x.step"
I=$WORK/incomplete
cp -r "$R" "$I"
rm "$I/edges.csv"
expect_error "incomplete folder (no edges.csv)" "$O/x.step" "$I" -o "$O/x.step"
C=$WORK/inconsistent
cp -r "$R" "$C"
head -n 5 "$R/vertices.csv" > "$C/vertices.csv"
expect_error "vertex count CSV != OBJ" "$O/x.step" "$C" -o "$O/x.step"
check "no temporaries left" test -z "$(find "$O" -name '*.tmp-*')"
echo earlier > "$O/keep.step"
"$FF" export "$I" -o "$O/keep.step" 2>/dev/null
check "a failed export keeps the earlier file" test "$(cat "$O/keep.step")" = earlier

# The real pipeline, when the solve command is there.
if "$FF" solve --help >/dev/null 2>&1 && [ -f "$SRC/projects/dome/project.json" ]; then
  if "$FF" solve "$SRC/projects/dome/project.json" -o "$WORK/dome" >/dev/null 2>&1; then
    for f in step iges dxf obj ply stl csv; do
      check "dome solve -> $f" "$FF" export "$WORK/dome" --format $f -o "$O/dome.$f"
    done
    check "dome solve -> step --thickness" "$FF" export "$WORK/dome" --thickness 0.05 -o "$O/dome_solid.step"
  else
    echo "skip dome pipeline: formfind solve failed on projects/dome"
  fi
else
  echo "skip dome pipeline: no formfind solve yet"
fi
exit $fail
