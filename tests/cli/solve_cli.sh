#!/usr/bin/env bash
# formfind solve end to end (issue 3): a bundled project solves with exit 0 and the four result
# files with their exact columns; an infeasible H exits 1 with the smallest admissible H in the
# message and leaves the earlier result untouched.
# Usage: bash solve_cli.sh /path/to/formfind /path/to/source
set -euo pipefail
FORMFIND=$(realpath "$1")
SRC=$(realpath "$2")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for method in newton flips ipopt; do
  out="$WORK/courtyard-$method"
  "$FORMFIND" solve "$SRC/projects/courtyard/project.json" -o "$out" --method "$method" -q > "$WORK/log" ||
    fail "courtyard $method exited $? ($(cat "$WORK/log"))"
  for f in shell.obj vertices.csv edges.csv report.json; do [ -s "$out/$f" ] || fail "$method: $f missing"; done
  [ "$(head -1 "$out/vertices.csv")" = "id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z" ] ||
    fail "vertices.csv header"
  [ "$(head -1 "$out/edges.csv")" = "i,j,dual_length,star,force_density,axial_force" ] || fail "edges.csv header"
  python3 - "$out" "$method" <<'PY' || fail "$method: report checks"
import json, sys
out, method = sys.argv[1], sys.argv[2]
r = json.load(open(out + "/report.json"))
for k in ["method", "H", "stress_scale", "converged", "iterations", "flips", "ipopt_status", "tension_edges",
          "equilibrium_residual", "min_dual_length", "capacity_residual", "total_load", "total_reaction",
          "max_height", "seconds"]:
    assert k in r, k
assert set(r["seconds"]) >= {"weights", "heights", "total"}
assert r["method"] == method and r["converged"] is True
assert r["equilibrium_residual"] < 1e-10, r["equilibrium_residual"]
assert abs(r["total_reaction"] - r["total_load"]) <= 1e-10 * r["total_load"]
if method != "newton":
    assert r["min_dual_length"] >= -1e-12 and r["tension_edges"] == 0
nv = sum(1 for l in open(out + "/shell.obj") if l.startswith("v "))
rows = sum(1 for _ in open(out + "/vertices.csv")) - 1
assert nv == rows == r["vertices"], (nv, rows)
faces = [tuple(int(t) for t in l.split()[1:4]) for l in open(out + "/shell.obj") if l.startswith("f ")]
edges = {tuple(sorted((f[a] - 1, f[(a + 1) % 3] - 1))) for f in faces for a in range(3)}
erows = sum(1 for _ in open(out + "/edges.csv")) - 1
assert len(edges) == erows, (len(edges), erows)
PY
done

# Infeasible H: refused (exit 1), message names the admissible H, the earlier result untouched.
out="$WORK/courtyard-newton"
before=$(cd "$out" && sha256sum shell.obj vertices.csv edges.csv report.json)
python3 -c "
import json; p = json.load(open('$SRC/projects/courtyard/project.json')); p['H'] = 0.5
p['plan'] = '$SRC/projects/courtyard/plan.obj'; json.dump(p, open('$WORK/bad.json', 'w'))"
set +e
"$FORMFIND" solve "$WORK/bad.json" -o "$out" > /dev/null 2> "$WORK/err"
code=$?
set -e
[ "$code" = 1 ] || fail "infeasible H exited $code"
grep -q "infeasible" "$WORK/err" && grep -q "use H >" "$WORK/err" || fail "message: $(cat "$WORK/err")"
after=$(cd "$out" && sha256sum shell.obj vertices.csv edges.csv report.json)
[ "$before" = "$after" ] || fail "earlier result changed"
[ -z "$(ls "$out" | grep -v -E '^(shell.obj|vertices.csv|edges.csv|report.json)$')" ] || fail "stray files in $out"
echo "solve_cli: OK"
