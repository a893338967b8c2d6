#!/usr/bin/env bash
# End-to-end test of `formfind blocks`: a small dome (the dome project's outline meshed coarsely)
# solved, packed and cut into blocks; the six files and their counts; per-vertex thickness; the
# bad inputs of issue 17: one line on stderr, exit 1, nothing written (an earlier cut untouched).
# Usage: bash blocks_cli.sh /path/to/formfind /path/to/source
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
rows() { echo $(( $(wc -l < "$1") - 1 )); }
json() { /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

cp "$SRC/projects/dome/outline.json" "$WORK/outline.json"
cat > "$WORK/project.json" <<'JSON'
{"plan": {"outline": "outline.json", "max_edge": 1.0}, "supports": "boundary", "loads": {"uniform": 1.0},
 "H": "auto", "method": "flips"}
JSON
S=$WORK/solve
"$FF" solve "$WORK/project.json" -o "$S" -q > /dev/null 2>&1
check "the small dome solves" test -f "$S/shell.obj"
V=$(grep -c '^v ' "$S/shell.obj")

O=$WORK/blocks
check "blocks exits 0" "$FF" blocks "$S" --thickness 0.12 -o "$O"
for f in blocks.step blocks.dxf blocks.obj blocks.ply blocks.csv report.json; do
  check "blocks wrote $f" test -s "$O/$f"
done
check "one file set, no temporary left" test "$(ls "$O" | wc -l)" -eq 6
check "blocks.csv header" test "$(head -1 "$O/blocks.csv")" = "block,vertex,volume,mass,top_area,max_joint_angle_deg"
N=$(rows "$O/blocks.csv")
check "one block per vertex ($N of $V)" test "$N" -eq "$V"
check "report: as many blocks" test "$(json "$O/report.json" "r['blocks']")" -eq "$N"
check "report: springers are the supports" test "$(json "$O/report.json" "r['springers']")" -eq "$(awk -F, 'NR>1 && $9==1' "$S/vertices.csv" | wc -l)"
check "report: volumes add up" test "$(json "$O/report.json" "int(r['volume']['relative_difference'] < 1e-9)")" -eq 1
check "report: p95 <= max" test "$(json "$O/report.json" "int(r['joint_angle_deg']['p95'] <= r['joint_angle_deg']['max'])")" -eq 1
check "step: one solid per block" test "$(grep -c MANIFOLD_SOLID_BREP "$O/blocks.step")" -eq "$N"
check "step: named blocks" grep -q "'block_0'" "$O/blocks.step"
check "obj: one object per block" test "$(grep -c '^o block_' "$O/blocks.obj")" -eq "$N"
check "ply: block and kind per face" grep -q "property int block" "$O/blocks.ply"

# --friction-deg moves the count, not the angles.
check "friction 10 deg" "$FF" blocks "$S" --thickness 0.12 --friction-deg 10 -o "$WORK/f10"
check "more joints over 10 than over 30 deg" test "$(json "$WORK/f10/report.json" "r['joint_angle_deg']['over_friction']")" -ge "$(json "$O/report.json" "r['joint_angle_deg']['over_friction']")"

# Per-vertex thickness from a CSV.
awk -F, 'NR==1{print "id,thickness"} NR>1{printf "%d,%.3f\n", $1, 0.08 + 0.04 * ($1 % 3)}' "$S/vertices.csv" > "$WORK/t.csv"
check "thickness from a CSV" "$FF" blocks "$S" --thickness "$WORK/t.csv" -o "$WORK/tcsv"
check "report: thickness range of the CSV" test "$(json "$WORK/tcsv/report.json" "r['thickness']['min'] == 0.08 and r['thickness']['max'] == 0.16")" = True

# Packing cells on the shell's packing.
P=$WORK/packed
"$FF" pack "$S/shell.obj" -o "$P" -q > /dev/null 2>&1
check "packing cells of a packing folder" "$FF" blocks "$P" --thickness 0.1 --cells packing -o "$WORK/pblocks"
check "packing cells: no springers (no supports in a packing folder)" test "$(json "$WORK/pblocks/report.json" "r['springers']")" -eq 0

# Bad inputs: one line, exit 1, the earlier cut in $O untouched, no new folder.
sum_before=$(cd "$O" && md5sum * | md5sum)
refuse() {  # refuse "description" "expected words" args...
  local what=$1 words=$2; shift 2
  local err
  err=$("$FF" blocks "$@" 2>&1 >/dev/null)
  local rc=$?
  check "$what: exit 1" test "$rc" -eq 1
  check "$what: one line" test "$(printf '%s\n' "$err" | wc -l)" -eq 1
  check "$what: says '$words'" grep -q -- "$words" <<< "$err"
}
refuse "thickness 0" "positive number" "$S" --thickness 0 -o "$O"
refuse "thickness -0.1" "positive number" "$S" --thickness -0.1 -o "$O"
refuse "thickness nan" "positive number" "$S" --thickness nan -o "$O"
refuse "thickness too large" "at vertex" "$S" --thickness 40 -o "$O"
refuse "thickness neither number nor file" "neither a number nor a CSV" "$S" --thickness thick -o "$O"
refuse "not a result folder" "neither shell.obj" "$WORK" --thickness 0.1 -o "$O"
refuse "a file, not a folder" "is a file" "$S/shell.obj" --thickness 0.1 -o "$O"
refuse "packing cells without a packing" "holds no packing" "$S" --thickness 0.1 --cells packing -o "$O"
refuse "dual cells of a packing folder" "is a packing folder" "$P" --thickness 0.1 -o "$O"
refuse "unknown cells" "--cells voronoi" "$S" --thickness 0.1 --cells voronoi -o "$O"
refuse "unknown unit" "unknown length unit" "$S" --thickness 0.1 --unit furlong -o "$O"
sum_solve=$(cd "$S" && md5sum * | md5sum)
refuse "into the result folder itself" "result folder itself" "$S" --thickness 0.1 -o "$S"
check "the result folder untouched" test "$(cd "$S" && md5sum * | md5sum)" = "$sum_solve"
# projects/outline solved with plain Newton keeps two tension edges: its cells overlap.
"$FF" solve "$SRC/projects/outline/project.json" -o "$WORK/tension" -q > /dev/null 2>&1
refuse "tension members" "tension member" "$WORK/tension" --thickness 0.1 -o "$WORK/never"
check "earlier cut untouched" test "$(cd "$O" && md5sum * | md5sum)" = "$sum_before"
check "no folder for a refused cut" test ! -e "$WORK/never"
exit $fail
