#!/usr/bin/env bash
# formfind pack --project P --reequilibrate [--reequilibrate-method capacity|equilibrium-weights]
# on a coarse mesh of the bundled dome outline:
#   0. the default (capacity: alternate packing and re-solve with the project's method) on a dome of
#      rise 4 with method ipopt ends packed AND compression-only: exit 0, both figures in report.json;
#   1. equilibrium-weights keeps the packed shell and solves the weights that balance it
#      (shell_equilibrium_weights.h); the steep (H auto) packed dome needs tension edges (measured),
#      so exit 2 with the honest message;
#   2. the capacity alternation by option and by project key; 3. bad values exit 1 naming them.
set -u
FF="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
project() {  # FILE PACKING_JSON [EXTRA_KEYS]
  cat > "$1" <<JSON
{"name": "small dome", "plan": {"outline": "$SRC/projects/dome/outline.json", "max_edge": 0.6},
 "supports": "boundary", "loads": {"uniform": 1.0}, "H": "auto", "method": "newton", ${3:-} "packing": $2}
JSON
}
num() { /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$1" "$2"; }

# 0. Default method (capacity) on a rise-4 dome with ipopt: packed and compression-only, exit 0.
project "$T/r.json" '{"tolerance": 1e-8}' '"rise": 4.0, "method": "ipopt",'
"$FF" pack --project "$T/r.json" --reequilibrate -o "$T/both" > "$T/both.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { cat "$T/both.log"; fail "rise-4 ipopt dome: exit $rc, expected 0 (packed and self-supporting)"; }
grep -q "packed and self-supporting" "$T/both.log" || { cat "$T/both.log"; fail "no success message"; }
grep -q "round 2 " "$T/both.log" || { cat "$T/both.log"; fail "no per-round progress"; }
R="$T/both/report.json"
[ "$(num "$R" "r['reequilibrate_method'] == 'capacity' and r['converged'] and len(r['rounds']) > 1")" = True ] || fail "capacity default / rounds"
[ "$(num "$R" "r['final']['tangency_max'] < 1e-8 and r['final']['equilibrium_residual'] < 1e-10 and r['final']['tension_edges'] == 0 and r['final']['min_dual_length'] >= -1e-12 and abs(r['final']['max_height'] - 4) < 1e-9")" = True ] \
  || fail "final figures: $(num "$R" "r['final']")"
for f in shell.obj vertices.csv edges.csv packed.obj spheres.csv report.json; do
  [ -s "$T/both/$f" ] || fail "missing $f"
done

# 1. equilibrium-weights: the packed shell in exact equilibrium, tension named, compression-only residual given.
project "$T/p.json" '{"tolerance": 1e-8}'
"$FF" pack --project "$T/p.json" --reequilibrate --reequilibrate-method equilibrium-weights -o "$T/ew" -q > "$T/ew.log" 2>&1
rc=$?
[ $rc -eq 2 ] || { cat "$T/ew.log"; fail "equilibrium-weights exit $rc, expected 2 (tension edges)"; }
grep -q "cannot both be met" "$T/ew.log" || { cat "$T/ew.log"; fail "no honest message"; }
grep -q "compression-only weights" "$T/ew.log" || { cat "$T/ew.log"; fail "compression-only residual not reported"; }
for f in shell.obj vertices.csv edges.csv packed.obj spheres.csv report.json; do
  [ -s "$T/ew/$f" ] || fail "missing $f"
done
R="$T/ew/report.json"
[ "$(num "$R" "r['reequilibrate_method']")" = equilibrium-weights ] || fail "method not reported"
[ "$(num "$R" "len(r['rounds']) == 1 and r['rounds'][0]['weights']['solver'] in ('lu', 'lu+scale')")" = True ] || fail "rounds / weights figures"
[ "$(num "$R" "r['final']['tangency_max'] < 1e-8 and r['final']['equilibrium_residual'] < 1e-10 and r['final']['tension_edges'] > 0 and r['final']['min_dual_length'] < 0")" = True ] \
  || fail "final figures: $(num "$R" "r['final']")"
[ "$(num "$R" "r['rounds'][0]['weights']['compression_only_residual'] > 1e-10 and not r['converged']")" = True ] || fail "compression-only residual"
# the written shell is the packed shell (same vertices)
[ "$(cmp -s <(grep '^v ' "$T/ew/shell.obj") <(grep '^v ' "$T/ew/packed.obj") && echo same)" = same ] || fail "shell.obj is not the packed shell"

# 2. Capacity alternation by option, and by the project key.
"$FF" pack --project "$T/p.json" --reequilibrate --reequilibrate-method capacity --rounds 3 -o "$T/cap" -q > "$T/cap.log" 2>&1
[ $? -eq 2 ] || { cat "$T/cap.log"; fail "capacity: expected exit 2"; }
[ "$(num "$T/cap/report.json" "r['reequilibrate_method'] == 'capacity' and len(r['rounds']) == 3")" = True ] || fail "capacity option"
project "$T/pc.json" '{"reequilibrate": true, "reequilibrate_method": "capacity", "rounds": 2}'
"$FF" pack --project "$T/pc.json" -o "$T/cap2" -q > "$T/cap2.log" 2>&1
[ "$(num "$T/cap2/report.json" "r['reequilibrate_method'] == 'capacity' and len(r['rounds']) == 2")" = True ] || fail "capacity project key"

# 3. Bad values: exit 1, named.
project "$T/bad.json" '{"reequilibrate_method": "flips"}'
"$FF" pack --project "$T/bad.json" --reequilibrate -o "$T/bad" > "$T/bad.log" 2>&1 && fail "bad reequilibrate_method accepted"
grep -q "packing.reequilibrate_method" "$T/bad.log" || { cat "$T/bad.log"; fail "bad key value not named"; }
"$FF" pack --project "$T/p.json" --reequilibrate --reequilibrate-method foo -o "$T/bad2" > "$T/bad2.log" 2>&1 && fail "bad option accepted"
"$FF" pack "$SRC/projects/dome/plan.obj" --reequilibrate-method capacity -o "$T/bad3" > "$T/bad3.log" 2>&1 && fail "method without --project accepted"
grep -q "need --project" "$T/bad3.log" || { cat "$T/bad3.log"; fail "method without --project: no clear message"; }
echo "OK"
