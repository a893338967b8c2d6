#!/usr/bin/env bash
# formfind fit (issue 15), end to end:
#   1. a shell made by `formfind solve` (method ipopt, H auto, rise 2) is the target, as its
#      shell.obj and as a CSV of its heights: both are recovered to 1e-8 of the diameter, exactly
#      balanced and compression-only, and the target is reported self-supporting;
#   2. projects/fit_dome and projects/fit_vault (corners, free edges): converged, equilibrium recomputed here from vertices.csv and edges.csv
#      (3D, relative to the largest load) <= 1e-12, every edge with a free end in compression, the
#      vertices.csv columns target_z and deviation agree with z, report.json's fit figures;
#   1b. "fit": {"supports": "free_heights"}: the solved shell tilted and raised is recovered (the
#      supports move to its heights), with fixed supports it is not;
#   1c. free edges: projects/cross_vault (four corners, arched free edges) solved with ipopt is
#      recovered from its heights, and a dome target is fitted in exact equilibrium recomputed
#      here from the files (the free chains' vertices included), every member in compression; the
#      same dome as a quad OBJ (split into fans) fits as closely;
#   3. refusals, exit 1 with one line on stderr and the output folder bit-for-bit untouched: no
#      target, a target that does not cover the plan, a fold, NaN heights (mesh and CSV), an image
#      target without min/max, a CSV with the wrong vertex count, "plan": "free".
# Usage: bash fit_cli.sh /path/to/formfind /path/to/source
set -uo pipefail
FF=$(realpath "$1")
SRC=$(realpath "$2")
PY=/usr/bin/python3
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }
cd "$WORK"

# --- 1. recovery of a solved shell ---
cp "$SRC/projects/dome/outline.json" .
cat > solve.json <<'JSON'
{"plan": {"outline": "outline.json", "max_edge": 1.0}, "loads": {"uniform": 1.5}, "method": "ipopt", "rise": 2.0}
JSON
"$FF" solve solve.json -o solved -q > /dev/null || fail "the solve of the target did not converge"
"$PY" - <<'PY' || fail "could not write the CSV target"
import csv
rows = list(csv.DictReader(open("solved/vertices.csv")))
with open("heights.csv", "w") as f:
    f.write("id,z\n")
    for r in rows:
        f.write("%s,%s\n" % (r["id"], r["z"]))
PY
for kind in mesh csv; do
  if [ $kind = mesh ]; then t='{"mesh": "solved/shell.obj"}'; else t='{"csv": "heights.csv"}'; fi
  cat > fit_$kind.json <<JSON
{"plan": {"outline": "outline.json", "max_edge": 1.0}, "loads": {"uniform": 1.5}, "target": $t}
JSON
  "$FF" fit fit_$kind.json -o fit_$kind > fit_$kind.log 2>&1 || { cat fit_$kind.log; fail "fit of the solved shell ($kind) exit $?"; }
  "$PY" - fit_$kind <<'PY' || fail "recovery ($kind)"
import json, sys
r = json.load(open(sys.argv[1] + "/report.json"))
f = r["fit"]
assert r["converged"] and f["converged"], r["message"]
assert f["deviation"]["max_relative"] <= 1e-8, f["deviation"]
assert f["target_self_supporting"], f
assert r["equilibrium_residual"] <= 1e-12 and r["tension_edges"] == 0, r
print("recovered: max deviation %.3e of the diameter" % f["deviation"]["max_relative"])
PY
  ok "a solved shell is recovered from a $kind target"
done

# --- 1b. free support heights: the solved shell tilted and raised (still self-supporting, its supports
# now at other heights than the project's 0) is recovered with "supports": "free_heights" ---
"$PY" - <<'PY' || fail "could not write the tilted CSV target"
import csv
rows = list(csv.DictReader(open("solved/vertices.csv")))
with open("tilted.csv", "w") as f:
    f.write("id,z\n")
    for r in rows:
        f.write("%s,%.17g\n" % (r["id"], float(r["z"]) + 0.1 * float(r["x"]) - 0.05 * float(r["y"]) + 0.4))
PY
for supports in free_heights fixed; do
  cat > fit_$supports.json <<JSON
{"plan": {"outline": "outline.json", "max_edge": 1.0}, "loads": {"uniform": 1.5}, "target": {"csv": "tilted.csv"},
 "fit": {"supports": "$supports"}}
JSON
  "$FF" fit fit_$supports.json -o fit_$supports > fit_$supports.log 2>&1 || { cat fit_$supports.log; fail "fit with supports $supports exit $?"; }
done
grep -q "support heights fitted" fit_free_heights.log || fail "no support-height line: $(cat fit_free_heights.log)"
"$PY" - fit_free_heights fit_fixed <<'PY' || fail "free support heights"
import csv, json, sys
free, fixed = (json.load(open(d + "/report.json")) for d in sys.argv[1:3])
f = free["fit"]
assert free["converged"] and f["supports"] == "free_heights", free["message"]
assert f["deviation"]["max_relative"] <= 1e-8 and f["deviation"]["support_max"] <= 1e-8 * f["diameter"], f["deviation"]
assert free["equilibrium_residual"] <= 1e-12 and free["tension_edges"] == 0, free
for v in csv.DictReader(open(sys.argv[1] + "/vertices.csv")):
    if v["support"] == "1":
        assert abs(float(v["z"]) - float(v["target_z"])) <= 1e-8 * f["diameter"], v
g = fixed["fit"]
assert g["supports"] == "fixed" and g["deviation"]["support_max"] > 0.1, g["deviation"]
assert g["deviation"]["rms"] > 1e3 * max(f["deviation"]["rms"], 1e-12), (g["deviation"], f["deviation"])
print("tilted target: free support heights max deviation %.3e of the diameter; fixed supports RMS %.3e"
      % (f["deviation"]["max_relative"], g["deviation"]["rms"]))
PY
ok "free support heights follow a tilted, raised self-supporting target; fixed supports cannot"

# --- 1c. free edges: the cross vault on its corners ---
"$PY" - "$SRC/projects/cross_vault/project.json" <<'PY' || fail "could not write the cross-vault projects"
import json, sys
p = json.load(open(sys.argv[1]))
p["plan"]["outline"] = sys.argv[1].rsplit("/", 1)[0] + "/outline.json"
p["method"] = "ipopt"
json.dump(p, open("vault.json", "w"))
PY
"$FF" solve vault.json -o vault_solved -q > /dev/null || fail "the solve of the cross vault did not converge"
"$PY" - <<'PY' || fail "could not write the vault targets"
import csv, json
rows = list(csv.DictReader(open("vault_solved/vertices.csv")))
with open("vault_heights.csv", "w") as f, open("vault_dome.csv", "w") as g:
    f.write("id,z\n")
    g.write("id,z\n")
    for r in rows:
        x, y = float(r["x"]), float(r["y"])
        f.write("%s,%s\n" % (r["id"], r["z"]))
        g.write("%s,%.17g\n" % (r["id"], 3.0 * (1 - ((x - 5) ** 2 + (y - 5) ** 2) / 50)))
n = 30  # the same dome as a quad mesh, as modelling programs export it
with open("vault_quads.obj", "w") as f:
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = -0.25 + 10.5 * i / n, -0.25 + 10.5 * j / n
            f.write("v %.12g %.12g %.12g\n" % (x, y, 3.0 * (1 - ((x - 5) ** 2 + (y - 5) ** 2) / 50)))
    for j in range(n):
        for i in range(n):
            a = 1 + j * (n + 1) + i
            f.write("f %d %d %d %d\n" % (a, a + 1, a + n + 2, a + n + 1))
p = json.load(open("vault.json"))
for name in ("heights", "dome", "quads"):
    p["target"] = {"mesh": "vault_quads.obj"} if name == "quads" else {"csv": "vault_%s.csv" % name}
    json.dump(p, open("fit_vault_%s.json" % name, "w"))
PY
for name in heights dome quads; do
  "$FF" fit fit_vault_$name.json -o fit_vault_$name > fit_vault_$name.log 2>&1 ||
    { cat fit_vault_$name.log; fail "fit of the cross vault ($name) exit $?"; }
done
"$PY" - fit_vault_heights fit_vault_dome "$SRC" <<'PY' || fail "free edges"
import json, sys
sys.path.insert(0, sys.argv[3] + "/tests/cli")
import result_equilibrium
rec, dome = (json.load(open(d + "/report.json")) for d in sys.argv[1:3])
assert rec["converged"] and rec["fit"]["target_self_supporting"], rec["message"]
assert rec["fit"]["deviation"]["max_relative"] <= 1e-8, rec["fit"]["deviation"]
f = dome["fit"]
assert dome["converged"] and not f["target_self_supporting"], dome["message"]
assert dome["tension_edges"] == 0 and dome["equilibrium_residual"] <= 1e-12, dome
worst, V, E = result_equilibrium.residual(sys.argv[2])
assert worst <= 1e-12, worst
for e in E:
    if V[int(e["i"])]["support"] == "0" or V[int(e["j"])]["support"] == "0":
        assert float(e["force_density"]) >= 0, e
assert sum(v["support"] == "1" for v in V) == 4
q = json.load(open("fit_vault_quads/report.json"))
assert q["converged"] and q["fit"]["target"] == "mesh", q["message"]
assert abs(q["fit"]["deviation"]["rms"] - f["deviation"]["rms"]) <= 0.01 * f["deviation"]["rms"], (q["fit"], f)
print("cross vault: recovered to %.3e of the diameter; dome target RMS %.3e m (max %.3e), residual %.3e; "
      "as quads RMS %.3e m" % (rec["fit"]["deviation"]["max_relative"], f["deviation"]["rms"], f["deviation"]["max"],
                               worst, q["fit"]["deviation"]["rms"]))
PY
ok "a vault on its corners with free edges is recovered, and a dome fitted to it in exact compression"

# --- 2. the bundled projects (fit_vault: on four corners, with free edges) ---
for name in fit_dome fit_vault; do
"$FF" fit "$SRC/projects/$name/project.json" -o $name > $name.log 2>&1 || { cat $name.log; fail "projects/$name exit $?"; }
"$PY" - $name "$SRC" <<'PY' || fail "projects/$name's result"
import json, sys
d = sys.argv[1]
sys.path.insert(0, sys.argv[2] + "/tests/cli")
import result_equilibrium
r = json.load(open(d + "/report.json"))
f = r["fit"]
assert r["converged"] and f["converged"], r["message"]
assert r["tension_edges"] == 0 and r["equilibrium_residual"] <= 1e-12, r
assert f["target"] == "mesh" and f["supports"] == "fixed" and f["plan"] == "fixed", f
assert not f["target_self_supporting"], f
assert len(r.get("free_edges", [])) == (4 if d == "fit_vault" else 0), r.get("free_edges")
dev = f["deviation"]
assert 0 < dev["rms"] <= dev["max"] and abs(dev["rms_relative"] * f["diameter"] - dev["rms"]) <= 1e-15 * dev["rms"] * 10, dev
worst, V, E = result_equilibrium.residual(d)
worst_dev = max(abs(float(v["z"]) - float(v["target_z"]) - float(v["deviation"])) for v in V)
assert worst_dev <= 1e-12, worst_dev
assert max(abs(float(v["deviation"])) for v in V) == dev["max"], "max deviation"
for e in E:
    if V[int(e["i"])]["support"] == "0" or V[int(e["j"])]["support"] == "0":
        assert float(e["force_density"]) >= 0, e
assert worst <= 1e-12, worst
print("%s: %d vertices, deviation RMS %.3e (%.3e of the diameter), max %.3e, residual %.3e, %d iterations"
      % (d, len(V), dev["rms"], dev["rms_relative"], dev["max"], worst, f["iterations"]))
PY
ok "projects/$name fits in exact compression-only equilibrium"
done

# --- 3. refusals ---
cp -r fit_mesh earlier
before=$(cd earlier && sha256sum * | sha256sum)
refuse() {  # name target-json words...
  local name=$1 target=$2
  shift 2
  cat > bad_$name.json <<JSON
{"plan": {"outline": "outline.json", "max_edge": 1.0}, "loads": {"uniform": 1.5}$target}
JSON
  "$FF" fit bad_$name.json -o earlier > /dev/null 2> err_$name.txt
  local code=$?
  [ $code -eq 1 ] || fail "$name: exit $code, expected 1"
  [ "$(wc -l < err_$name.txt)" -eq 1 ] || fail "$name: stderr is not one line: $(cat err_$name.txt)"
  for w in "$@"; do grep -qF -- "$w" err_$name.txt || fail "$name: '$w' not in: $(cat err_$name.txt)"; done
  [ "$(cd earlier && sha256sum * | sha256sum)" = "$before" ] || fail "$name: the output folder changed"
  [ -z "$(ls -A earlier | grep -v -e '^shell.obj$' -e '^vertices.csv$' -e '^edges.csv$' -e '^report.json$')" ] ||
    fail "$name: a stray file in the output folder: $(ls -A earlier)"
  ok "$name refused: $(cat err_$name.txt)"
}
printf 'v -1 -1 1\nv 1 -1 1\nv 0 1 1\nf 1 2 3\n' > small.obj
printf 'v -20 -20 1\nv 20 -20 1\nv 0 20 1\nv -20 -20 2\nv 20 -20 2\nv 0 20 2\nf 1 2 3\nf 4 6 5\n' > fold.obj
printf 'v -9 -9 1\nv 9 -9 nan\nv 0 9 1\nf 1 2 3\n' > nan.obj
"$PY" -c "
import csv
rows = list(csv.DictReader(open('solved/vertices.csv')))
open('nan.csv', 'w').write('id,z\n' + ''.join('%s,%s\n' % (r['id'], 'nan' if r['id'] == '5' else r['z']) for r in rows))
open('short.csv', 'w').write('id,z\n' + ''.join('%s,%s\n' % (r['id'], r['z']) for r in rows[:-1]))
"
printf '\x89PNG' > h.png
refuse no_target '' 'no "target"'
refuse not_covering ', "target": {"mesh": "small.obj"}' 'does not cover the plan' 'vertices'
refuse fold ', "target": {"mesh": "fold.obj"}' 'not a height field' 'plan vertex 0'
refuse nan_mesh ', "target": {"mesh": "nan.obj"}' 'nan.obj' 'non-finite'
refuse nan_csv ', "target": {"csv": "nan.csv"}' 'nan.csv'
refuse image_without_range ', "target": {"image": "h.png"}' 'target.image needs "min" and "max"'
refuse wrong_count ', "target": {"csv": "short.csv"}' 'short.csv' 'rows but the mesh has'
refuse plan_free ', "target": {"csv": "heights.csv"}, "fit": {"plan": "free"}' 'fit.plan = "free"' 'not supported yet'
echo "all fit CLI checks passed"
