#!/usr/bin/env bash
# formfind solve with free edges (issue 14), end to end on the bundled projects:
#   1. projects/cross_vault (a square on its four corners, free edges arched by 0.1): converged,
#      4 free chains in report.json (each with its sag), every free vertex in equilibrium (recomputed here from
#      edges.csv and vertices.csv, 3D, relative to the largest load), no reaction at a free vertex,
#      every free edge in compression, the rise met;
#   2. projects/oculus: one closed chain around the opening, in compression; projects/arcade (method
#      ipopt): 12 free arches (10 between the supports, 2 open ends), compression-only;
#   3. methods ipopt and flips on both projects: compression-only (tension_edges
#      0, every edge with a free end has force density >= 0), the same equilibrium checks;
#   4. the force diagram in DXF (formfind export --force-diagram) read back here without dxflib: one LINE
#      per edge on the FORCE_* layers, one POINT per chain at report.json's dual_point, every closing line
#      ending at one of them;
#   5. formfind pack --project on the cross vault and the oculus: packed (exit 0, tangency <= 1e-8), the
#      free edges moved as a whole (report.json free_edges, free_edge_shape <= the tolerance, free_edge_offset),
#      the corners where they were; with --reequilibrate the vault is packed and self-supporting;
#   6. refusals, exit 1 with one line and the folder untouched: a straight free edge (corners without
#      "free_edges", also with method ipopt and flips), a sag outside (0, 0.5), "segments" on a mesh plan.
# Usage: bash free_edges_cli.sh /path/to/formfind /path/to/source
set -uo pipefail
FF=$(realpath "$1")
SRC=$(realpath "$2")
PY=/usr/bin/python3
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }

# Recomputes equilibrium from the written files; prints the worst residual and checks the report.
check() {  # dir chains closed rise [compression]
  "$PY" - "$SRC" "$@" <<'PY' || exit 1
import json, sys
sys.path.insert(0, sys.argv.pop(1) + "/tests/cli")
import result_equilibrium
d, chains, closed, rise = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "closed", sys.argv[4]
compression = len(sys.argv) > 5
r = json.load(open(d + "/report.json"))
assert r["converged"], r["message"]
assert len(r["free_edges"]) == chains, r["free_edges"]
worst, V, E = result_equilibrium.residual(d)
for row in V:
    if row["support"] == "0":
        assert float(row["reaction_x"]) == float(row["reaction_y"]) == float(row["reaction_z"]) == 0, row
# Members carry about 300 times a vertex load here; the standard: <= 1e-12 of the largest load.
assert worst <= 1e-12, worst
assert abs(worst - r["equilibrium_residual"]) < 1e-13, (worst, r["equilibrium_residual"])
for c in r["free_edges"]:
    assert c["closed"] == closed and c["min_axial_force"] > 0, c
    assert closed or len(c["supports"]) == 2, c
    # The arched chains' sag as built ("free_edges": {"sag": 0.1}), to the mesh's discretisation.
    assert ("sag" in c) == (not closed), c
    assert closed or abs(c["sag"] - 0.1) < 1e-3, c
if rise != "-":
    assert abs(r["max_height"] - float(rise)) < 1e-9, r["max_height"]
if compression:
    assert r["tension_edges"] == 0, r["tension_edges"]
    support = [row["support"] == "1" for row in V]
    for e in E:
        i, j = int(e["i"]), int(e["j"])
        assert support[i] and support[j] or float(e["force_density"]) >= -1e-12, e
print("recomputed residual %.2e, %d chains" % (worst, chains))
PY
}

"$FF" solve "$SRC/projects/cross_vault/project.json" -o "$WORK/vault" > "$WORK/vault.log" 2>&1 || fail "cross_vault: $(tail -2 "$WORK/vault.log")"
check "$WORK/vault" 4 open 3 && ok "cross vault on its corners: 4 closed free edges in compression, rise 3"
"$FF" solve "$SRC/projects/oculus/project.json" -o "$WORK/oculus" > "$WORK/oculus.log" 2>&1 || fail "oculus: $(tail -2 "$WORK/oculus.log")"
check "$WORK/oculus" 1 closed - && ok "oculus: one closed chain in compression"
"$FF" solve "$SRC/projects/arcade/project.json" -o "$WORK/arcade" > "$WORK/arcade.log" 2>&1 || fail "arcade: $(tail -2 "$WORK/arcade.log")"
check "$WORK/arcade" 12 open 2.5 compression && ok "arcade (ipopt): 12 free arches in compression, no tension member, rise 2.5"
# The force diagram in DXF: the group codes read here, independently of the exporter's dxflib.
"$FF" export "$WORK/vault" --force-diagram -o "$WORK/vault/force.dxf" > /dev/null 2>&1 || fail "export --force-diagram"
"$PY" - "$WORK/vault" <<'PY' || fail "force diagram DXF"
import json, sys
d = sys.argv[1]
r = json.load(open(d + "/report.json"))
tokens = [t.strip() for t in open(d + "/force.dxf").read().split("\n")]
pairs = list(zip(tokens[0::2], tokens[1::2]))
entities, current = [], None
for code, value in pairs:
    if code == "0":
        current = {"type": value}
        entities.append(current)
    elif current is not None:
        current.setdefault(code, value)
lines = [e for e in entities if e["type"] == "LINE" and e.get("8", "").startswith("FORCE_")]
points = [e for e in entities if e["type"] == "POINT" and e.get("8") == "FORCE_POINTS"]
assert len(lines) == r["edges"], (len(lines), r["edges"])
assert len(points) == len(r["free_edges"]) == 4, points
for p, c in zip(points, r["free_edges"]):
    assert abs(float(p["10"]) - c["dual_point"][0]) < 1e-9 and abs(float(p["20"]) - c["dual_point"][1]) < 1e-9, (p, c)
closing = [e for e in lines if e["8"] == "FORCE_CLOSING"]
assert len(closing) == sum(c["vertices"] - 1 for c in r["free_edges"]), len(closing)
for e in closing:
    assert min(abs(float(e["11"]) - c["dual_point"][0]) + abs(float(e["21"]) - c["dual_point"][1]) for c in r["free_edges"]) < 1e-9, e
assert sum(e["8"] == "FORCE_TENSION" for e in lines) == r["tension_edges"]
PY
ok "cross vault force diagram in DXF: one line per edge, the 4 dual points p_c, every closing line ends at one"
for m in ipopt flips; do
  "$FF" solve "$SRC/projects/cross_vault/project.json" --method $m -o "$WORK/vault-$m" > "$WORK/vault-$m.log" 2>&1 || fail "cross_vault $m: $(tail -2 "$WORK/vault-$m.log")"
  check "$WORK/vault-$m" 4 open 3 compression && ok "cross vault, $m: compression-only"
  "$FF" solve "$SRC/projects/oculus/project.json" --method $m -o "$WORK/oculus-$m" > "$WORK/oculus-$m.log" 2>&1 || fail "oculus $m: $(tail -2 "$WORK/oculus-$m.log")"
  check "$WORK/oculus-$m" 1 closed - compression && ok "oculus, $m: compression-only"
done

# Refusals: exit 1, one line naming the problem, the earlier result untouched.
before=$(md5sum "$WORK/vault/report.json")
refuse() {  # name project-json words...
  local name=$1 json=$2; shift 2
  mkdir -p "$WORK/$name" && cp "$SRC/projects/cross_vault/outline.json" "$WORK/$name/"
  echo "$json" > "$WORK/$name/project.json"
  "$FF" solve "$WORK/$name/project.json" -o "$WORK/vault" > "$WORK/$name.out" 2> "$WORK/$name.err"
  local rc=$?
  [ "$rc" = 1 ] || fail "$name: exit $rc, expected 1"
  [ "$(grep -c . "$WORK/$name.err")" = 1 ] || fail "$name: not one line: $(cat "$WORK/$name.err")"
  for w in "$@"; do grep -qF -- "$w" "$WORK/$name.err" || fail "$name: '$w' not in: $(cat "$WORK/$name.err")"; done
  [ "$(md5sum "$WORK/vault/report.json")" = "$before" ] || fail "$name: the earlier result changed"
  ok "$name refused: $(cat "$WORK/$name.err")"
}
for p in cross_vault oculus; do
  "$FF" pack --project "$SRC/projects/$p/project.json" -o "$WORK/pack-$p" -q > "$WORK/pack-$p.out" 2>&1 \
    || fail "pack $p: exit $? $(cat "$WORK/pack-$p.out")"
  grep -q "free edge(s) moved as a whole" "$WORK/pack-$p.out" || fail "pack $p: no free-edge line: $(cat "$WORK/pack-$p.out")"
  "$PY" - "$WORK/pack-$p" "$p" <<'PY' || fail "pack $p: report"
import json, sys
folder, name = sys.argv[1], sys.argv[2]
r = json.load(open(folder + "/report.json"))
assert r["converged"] and r["tangency_max"] <= 1e-8, r["message"]
assert r["free_edges"] == (4 if name == "cross_vault" else 1), r["free_edges"]
assert r["free_edge_shape"] <= 1e-8 and r["free_edge_offset"] > 0, (r["free_edge_shape"], r["free_edge_offset"])
def verts(path):
    return [tuple(map(float, l.split()[1:4])) for l in open(path) if l.startswith("v ")]
shell, packed = verts(folder + "/shell.obj"), verts(folder + "/packed.obj")
if name == "cross_vault":  # the four corners (supports) did not move; the edges moved by less than a mm
    corners = [i for i, p in enumerate(shell) if p[0] in (0.0, 10.0) and p[1] in (0.0, 10.0)]
    assert len(corners) == 4 and all(shell[i] == packed[i] for i in corners), corners
    assert r["free_edge_offset"] < 1e-3, r["free_edge_offset"]
print(f"ok: pack {name}: tangency {r['tangency_max']:.2e}, free edges moved by up to {r['free_edge_offset']:.3g}")
PY
done
"$FF" pack --project "$SRC/projects/cross_vault/project.json" --reequilibrate -o "$WORK/pack-re" -q > "$WORK/pack-re.out" 2>&1 \
  || fail "pack --reequilibrate cross_vault: exit $? $(tail -2 "$WORK/pack-re.out")"
grep -q "packed and self-supporting" "$WORK/pack-re.out" || fail "pack --reequilibrate: $(tail -1 "$WORK/pack-re.out")"
ok "pack --reequilibrate cross_vault: $(tail -1 "$WORK/pack-re.out")"

plan='"plan": {"outline": "outline.json", "max_edge": 0.8}, "supports": {"corners": true}'
refuse straight "{$plan}" "is straight in plan" '"free_edges": {"sag": 0.1}'
refuse sag "{$plan, \"free_edges\": {\"sag\": 0.7}}" "free_edges.sag = 0.7" "(0, 0.5)"
refuse straight-ipopt "{$plan, \"method\": \"ipopt\"}" "is straight in plan" "between supports"
refuse straight-flips "{$plan, \"method\": \"flips\"}" "is straight in plan" "between supports"
"$FF" mesh-plan "$SRC/projects/cross_vault/outline.json" -o "$WORK/plan.obj" --max-edge 1 > /dev/null 2>&1 || fail "mesh-plan"
mkdir -p "$WORK/segments" && cp "$WORK/plan.obj" "$WORK/segments/"
refuse segments '{"plan": "plan.obj", "supports": {"segments": [0]}}' "supports.segments names parts of an outline"
exit 0
