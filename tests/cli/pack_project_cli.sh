#!/usr/bin/env bash
# formfind pack --project [--reequilibrate] and formfind solve with a "packing" section, on a
# coarse mesh of the bundled dome outline: files written, figures in the reports, an unreachable
# target (too few rounds) and a bad "packing" key exit non-zero with one clear line.
set -u
FF="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

project() {  # project.sh FILE METHOD PACKING_JSON
  cat > "$1" <<JSON
{"name": "small dome", "plan": {"outline": "$SRC/projects/dome/outline.json", "max_edge": 0.6},
 "supports": "boundary", "loads": {"uniform": 1.0}, "H": "auto", "method": "$2", "packing": $3}
JSON
}
num() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$1" "$2"; }

# 1. pack --project --reequilibrate (newton): packed and in equilibrium, but the packed plan needs
#    tension edges (measured), so exit 2 naming them; files and figures present.
project "$T/p.json" newton '{"method": "degoes", "tolerance": 1e-8}'
"$FF" pack --project "$T/p.json" --reequilibrate -o "$T/re" -q > "$T/re.log" 2>&1
rc=$?
[ $rc -eq 2 ] || { cat "$T/re.log"; fail "reequilibrate exit $rc, expected 2 (tension edges)"; }
grep -q "tension edge" "$T/re.log" || { cat "$T/re.log"; fail "reequilibrate: tension edges not named"; }
for f in shell.obj vertices.csv edges.csv packed.obj spheres.csv report.json; do
  [ -s "$T/re/$f" ] || fail "reequilibrate: missing $f"
done
[ "$(num "$T/re/report.json" "r['converged'] == (r['tension_edges'] == 0)")" = True ] || fail "reequilibrate converged flag"
[ "$(num "$T/re/report.json" "r['final']['tangency_max'] < 1e-8 and r['final']['equilibrium_residual'] < 1e-10 and r['final']['folded_faces'] == 0")" = True ] \
  || fail "reequilibrate figures: $(num "$T/re/report.json" "r['final']")"
[ "$(num "$T/re/report.json" "all('tangency_max' in k['packing'] and 'equilibrium_residual' in k['solve'] for k in r['rounds'])")" = True ] \
  || fail "per-round figures missing"

# 2. Too few rounds: honest, exit 2, message on stderr, files still written.
"$FF" pack --project "$T/p.json" --reequilibrate --rounds 1 -o "$T/few" -q > "$T/few.log" 2>&1
rc=$?
[ $rc -eq 2 ] || { cat "$T/few.log"; fail "one round: exit $rc, expected 2"; }
grep -q "cannot both be met" "$T/few.log" || fail "one round: no honest message"
[ "$(num "$T/few/report.json" "r['converged']")" = False ] || fail "one round: converged in report"

# 3. A bad packing key: exit 1, the key named, nothing packed.
project "$T/bad.json" newton '{"iteratons": 3}'
"$FF" pack --project "$T/bad.json" -o "$T/bad" > "$T/bad.log" 2>&1 && fail "bad key accepted"
grep -q "packing.iteratons" "$T/bad.log" || { cat "$T/bad.log"; fail "bad key not named"; }
[ -e "$T/bad/packed.obj" ] && fail "bad key: packed.obj written"

# 4. pack --project without --reequilibrate: solve folder + packing of the solved shell.
"$FF" pack --project "$T/p.json" -o "$T/plain" -q > "$T/plain.log" 2>&1 || { cat "$T/plain.log"; fail "pack --project exit"; }
[ "$(num "$T/plain/report.json" "r['tangency_max'] < 1e-8 and r['hausdorff'] < 1e-3 and r['folded_faces'] == 0 and r['min_angle_deg'] > 5")" = True ] \
  || fail "pack --project figures"

# 5. formfind solve with a "packing" section: solve results plus the packing files next to them.
"$FF" solve "$T/p.json" -o "$T/solve" -q > "$T/solve.log" 2>&1 || { cat "$T/solve.log"; fail "solve with packing exit"; }
for f in shell.obj vertices.csv edges.csv report.json packed.obj spheres.csv packing_report.json; do
  [ -s "$T/solve/$f" ] || fail "solve with packing: missing $f"
done
[ "$(num "$T/solve/packing_report.json" "r['tangency_max'] < 1e-8 and r['folded_faces'] == 0 and r['min_angle_deg'] > 5")" = True ] \
  || fail "solve packing figures"
[ "$(num "$T/solve/report.json" "r['converged'] and 'tangency_max' not in r")" = True ] || fail "solve report changed"
"$FF" solve "$T/bad.json" -o "$T/solvebad" > "$T/solvebad.log" 2>&1 && fail "solve: bad packing key accepted"
grep -q "packing.iteratons" "$T/solvebad.log" || fail "solve: bad packing key not named"
[ -e "$T/solvebad/shell.obj" ] && fail "solve: bad packing key, results written anyway"
echo "OK"
