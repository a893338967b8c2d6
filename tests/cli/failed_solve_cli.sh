#!/usr/bin/env bash
# formfind solve when a weight solver fails (issues 3 and 8): the best iterate is written as a
# whole set marked "converged": false, the exit code says which outcome it was, and stderr has the
# reason and its fix in at most three lines.
#   1. Newton iteration cap via the project key "max_iterations": exit 2, every result file of the
#      earlier converged run replaced (no mixture), report.json converged false, failure
#      "iteration_limit", the fix names "max_iterations"; the written shell is in equilibrium
#      (recomputed from edges.csv and vertices.csv); --max-iterations overrides the project key.
#   2. Newton line-search stall (courtyard at 3 x H auto): exit 2, failure "line_search", the H
#      that worked in the message.
#   3. Ipopt iteration cap: exit 2, ipopt_status Maximum_Iterations_Exceeded.
#   4. A packing left by an earlier run with a "packing" section is removed with a failed solve
#      (the shell it packed is gone), and so is an export of its spheres; the rest of the export
#      list still runs on the written result.
#   5. Bad input still exits 1 and leaves the folder untouched; a bad "max_iterations" is named.
#   6. --help documents the exit codes.
#   7. The export list is part of the result's all-or-nothing set: an export that fails (into a
#      missing folder) after the new result was staged exits 1 and leaves the earlier result and
#      its exports byte-identical; an export named like a result file is refused before the
#      solve; a run that succeeds replaces the result and every export together.
# Usage: bash failed_solve_cli.sh /path/to/formfind /path/to/source
set -uo pipefail
FF=$(realpath "$1")
SRC=$(realpath "$2")
PY=/usr/bin/python3
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }

# project NAME JSON-OVERRIDES: a copy of a bundled project with absolute paths and overrides.
project() {
  "$PY" - "$SRC" "$WORK/$1.json" "$2" "$3" <<'PY'
import json, os, sys
src, out, base, over = sys.argv[1], sys.argv[2], sys.argv[3], json.loads(sys.argv[4])
p = json.load(open(os.path.join(src, base)))
p["plan"] = os.path.join(src, os.path.dirname(base), p["plan"])
p.update(over)
json.dump(p, open(out, "w"))
PY
}
json() { "$PY" -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
lines() { grep -c . "$1" || true; }

# --- 1. Newton iteration cap through the project key ---
project dome_ok projects/dome/project.json '{"method": "newton"}'
project dome_cap projects/dome/project.json '{"method": "newton", "max_iterations": 1}'
OUT="$WORK/out"
"$FF" solve "$WORK/dome_ok.json" -o "$OUT" -q > "$WORK/ok.log" 2>&1 || fail "the uncapped dome does not solve: $(cat "$WORK/ok.log")"
snapshot "$OUT" > "$WORK/before"
"$FF" solve "$WORK/dome_cap.json" -o "$OUT" -q > "$WORK/cap.log" 2> "$WORK/cap.err"; rc=$?
[ $rc -eq 2 ] || fail "capped Newton exited $rc, expected 2: $(cat "$WORK/cap.err")"
[ "$(lines "$WORK/cap.err")" -le 3 ] || fail "more than 3 lines on stderr: $(cat "$WORK/cap.err")"
grep -q 'Newton on C did not converge: it reached its limit of 1 iteration' "$WORK/cap.err" || fail "no clear cap message: $(cat "$WORK/cap.err")"
grep -q '"max_iterations"' "$WORK/cap.err" || fail "the fix does not name the project key: $(cat "$WORK/cap.err")"
grep -q 'worked is' "$WORK/cap.err" && fail "an iteration cap blamed on H: $(cat "$WORK/cap.err")"
snapshot "$OUT" > "$WORK/after"
for f in shell.obj vertices.csv edges.csv report.json; do
  b=$(grep " ./$f\$" "$WORK/before" | cut -d' ' -f1); a=$(grep " ./$f\$" "$WORK/after" | cut -d' ' -f1)
  [ -n "$a" ] && [ "$a" != "$b" ] || fail "$f was not replaced by the failed solve (a mixture of old and new files)"
done
[ "$(wc -l < "$WORK/after")" -eq 4 ] || fail "the folder holds other files: $(cat "$WORK/after")"
grep -q tmp "$WORK/after" && fail "temporary files left: $(cat "$WORK/after")"
[ "$(json "$OUT/report.json" 'r["converged"]')" = False ] || fail "report.json is not converged false"
[ "$(json "$OUT/report.json" 'r["failure"]')" = iteration_limit ] || fail "failure is not iteration_limit"
[ "$(json "$OUT/report.json" 'r["iterations"] in (1, 2)')" = True ] || fail "iterations is not 1 (or 1 + 1 outside Eq. 8)"
grep -qF "$(json "$OUT/report.json" 'r["message"]')" "$WORK/cap.err" || fail "stderr and report.json messages differ"
# The written shell is in equilibrium for its own weights (heights solved exactly) and misses the targets.
"$PY" - "$OUT" <<'PY' || fail "the written best iterate is not a consistent shell"
import csv, json, math, os, sys
d = sys.argv[1]
V = {int(r["id"]): r for r in csv.DictReader(open(os.path.join(d, "vertices.csv")))}
res = {i: 0.0 for i in V}
for e in csv.DictReader(open(os.path.join(d, "edges.csv"))):
    i, j, q = int(e["i"]), int(e["j"]), float(e["force_density"])
    dz = float(V[i]["z"]) - float(V[j]["z"])
    res[i] += q * dz; res[j] -= q * dz
free = [i for i in V if V[i]["support"] == "0"]
mx = max(float(V[i]["load"]) for i in free)
r = max(abs(res[i] - float(V[i]["load"])) for i in free) / mx
cap = max(abs(float(V[i]["dual_area"]) - float(V[i]["target_dual_area"])) / float(V[i]["target_dual_area"]) for i in free)
zs = [float(V[i]["z"]) for i in V]
rep = json.load(open(os.path.join(d, "report.json")))
print("best iterate: equilibrium residual %.3e (report %.3e), capacity error %.3e (report %.3e), max z %.4g" %
      (r, rep["equilibrium_residual"], cap, rep["capacity_residual"], max(zs)))
ok = all(math.isfinite(z) for z in zs) and r < 1e-10 and cap > 1e-9 and abs(cap - rep["capacity_residual"]) <= 1e-9 * cap
sys.exit(0 if ok else 1)
PY
ok "Newton cap via \"max_iterations\": exit 2, whole set replaced, converged false, equilibrium of the written shell"
# The option overrides the key: with --max-iterations 100 the same project converges.
"$FF" solve "$WORK/dome_cap.json" --max-iterations 100 -o "$WORK/override" -q > /dev/null 2>&1 || fail "--max-iterations does not override the project key"
ok "--max-iterations overrides the project's max_iterations"

# --- 2. Newton line-search stall: the fix is about H (courtyard at 3 x H auto runs away after 251
#        iterations; --max-iterations 400 lets it get there) ---
"$FF" solve "$SRC/projects/courtyard/project.json" --method newton -o "$WORK/court_auto" -q > /dev/null 2>&1 || fail "courtyard newton does not solve"
H3=$(json "$WORK/court_auto/report.json" '3 * r["H"]')
project court_stall projects/courtyard/project.json "{\"method\": \"newton\", \"H\": $H3}"
"$FF" solve "$WORK/court_stall.json" --max-iterations 400 -o "$WORK/stall" -q > /dev/null 2> "$WORK/stall.err"; rc=$?
[ $rc -eq 2 ] || fail "stalled Newton exited $rc, expected 2: $(cat "$WORK/stall.err")"
[ "$(lines "$WORK/stall.err")" -le 3 ] || fail "more than 3 lines on stderr"
grep -q 'line search stalled' "$WORK/stall.err" && grep -q 'worked is' "$WORK/stall.err" || fail "stall message: $(cat "$WORK/stall.err")"
[ "$(json "$WORK/stall/report.json" 'r["failure"]')" = line_search ] || fail "failure is not line_search"
[ "$(json "$WORK/stall/report.json" 'r["equilibrium_residual"] < 1e-9')" = True ] || fail "stalled iterate not in equilibrium"
ok "Newton stall at 3 x H auto: exit 2, failure line_search, the H that worked named"

# --- 3. Ipopt iteration cap ---
"$FF" solve "$SRC/projects/dome/project.json" --method ipopt --max-iterations 1 -o "$WORK/ipopt" -q > /dev/null 2> "$WORK/ipopt.err"; rc=$?
[ $rc -eq 2 ] || fail "capped Ipopt exited $rc, expected 2: $(cat "$WORK/ipopt.err")"
[ "$(lines "$WORK/ipopt.err")" -le 3 ] || fail "more than 3 lines on stderr"
grep -q 'Maximum_Iterations_Exceeded after 1 iterations' "$WORK/ipopt.err" || fail "ipopt message: $(cat "$WORK/ipopt.err")"
[ "$(json "$WORK/ipopt/report.json" 'r["ipopt_status"]')" = Maximum_Iterations_Exceeded ] || fail "ipopt_status"
[ "$(json "$WORK/ipopt/report.json" '(r["converged"], r["failure"])')" = "(False, 'iteration_limit')" ] || fail "ipopt report"
ok "Ipopt cap: exit 2, converged false, status Maximum_Iterations_Exceeded"

# --- 4. A packing of an earlier shell does not survive a failed solve; exports still run ---
project dome_pack projects/dome/project.json '{"method": "newton", "packing": {"iterations": 2}, "export": [{"format": "dxf", "file": "spheres.dxf", "spheres": true}]}'
"$FF" solve "$WORK/dome_pack.json" -o "$WORK/packed" -q > "$WORK/pack.log" 2>&1; rc=$?
{ [ $rc -eq 0 ] || [ $rc -eq 3 ]; } || fail "solve with packing exited $rc: $(cat "$WORK/pack.log")"
[ -f "$WORK/packed/packed.obj" ] && [ -f "$WORK/packed/spheres.csv" ] || fail "no packing written"
[ -s "$WORK/packed/spheres.dxf" ] || fail "the spheres export was not written: $(cat "$WORK/pack.log")"
project dome_pack_cap projects/dome/project.json '{"method": "newton", "max_iterations": 1, "packing": {"iterations": 2}, "export": [{"format": "csv", "file": "shell_export.csv"}, {"format": "dxf", "file": "spheres.dxf", "spheres": true}]}'
"$FF" solve "$WORK/dome_pack_cap.json" -o "$WORK/packed" -q > "$WORK/packcap.log" 2> "$WORK/packcap.err"; rc=$?
[ $rc -eq 2 ] || fail "failed solve with packing exited $rc: $(cat "$WORK/packcap.err")"
for f in packed.obj spheres.csv packing_report.json; do
  [ -e "$WORK/packed/$f" ] && fail "$f of the earlier shell left beside the failed solve"
done
grep -q 'packing: skipped' "$WORK/packcap.log" || fail "the skipped packing is not said"
[ -s "$WORK/packed/shell_export_members.csv" ] || fail "the export list did not run on the written result: $(cat "$WORK/packcap.log")"
[ -e "$WORK/packed/spheres.dxf" ] && fail "the spheres export of the earlier packing left beside the failed solve"
grep -q 'spheres.dxf skipped: the shell was not packed' "$WORK/packcap.log" || fail "the skipped spheres export is not said: $(cat "$WORK/packcap.log")"
ok "failed solve: the earlier packing and its spheres export removed with the set, other exports written"

# --- 5. Bad input: exit 1, nothing written ---
snapshot "$OUT" > "$WORK/before5"
project bad_iter projects/dome/project.json '{"max_iterations": 0}'
"$FF" solve "$WORK/bad_iter.json" -o "$OUT" -q > /dev/null 2> "$WORK/bad.err"; rc=$?
[ $rc -eq 1 ] || fail "max_iterations 0 exited $rc"
grep -q 'max_iterations must be a positive integer' "$WORK/bad.err" || fail "bad key not named: $(cat "$WORK/bad.err")"
project bad_h projects/dome/project.json '{"H": 0.01, "max_iterations": 1}'
"$FF" solve "$WORK/bad_h.json" -o "$OUT" -q > /dev/null 2> "$WORK/badh.err"; rc=$?
[ $rc -eq 1 ] || fail "infeasible H with a cap exited $rc"
grep -q 'is infeasible' "$WORK/badh.err" || fail "infeasible H message: $(cat "$WORK/badh.err")"
snapshot "$OUT" > "$WORK/after5"
cmp -s "$WORK/before5" "$WORK/after5" || fail "bad input changed the output folder"
ok "bad input (max_iterations 0, infeasible H) exits 1, folder untouched"

# --- 6. --help documents the exit codes ---
"$FF" solve --help > "$WORK/help" 2>&1
for w in "Exit codes" "  0 " "  1 " "  2 " "  3 " '"converged": false'; do
  grep -qF -- "$w" "$WORK/help" || fail "solve --help lacks '$w'"
done
ok "solve --help documents exit codes 0-3"

# --- 7. The export list is replaced all or nothing with the result ---
EXPORTS='[{"format": "obj", "file": "export.obj"}, {"format": "csv", "file": "net.csv"}]'
project dome_exp projects/dome/project.json "{\"method\": \"newton\", \"export\": $EXPORTS}"
"$FF" solve "$WORK/dome_exp.json" -o "$WORK/exp" -q > "$WORK/exp.log" 2>&1 || fail "the dome with exports does not solve: $(cat "$WORK/exp.log")"
for f in export.obj net_members.csv net_supports.csv; do [ -s "$WORK/exp/$f" ] || fail "export $f not written"; done
snapshot "$WORK/exp" > "$WORK/before7"
# Twice the load (every file differs), the same exports, then one into a folder that does not exist.
project dome_exp_bad projects/dome/project.json '{"method": "newton", "loads": {"uniform": 2.0}, "export": [{"format": "obj", "file": "export.obj"}, {"format": "csv", "file": "net.csv"}, {"format": "stl", "file": "no_such_folder/shell.stl"}]}'
"$FF" solve "$WORK/dome_exp_bad.json" -o "$WORK/exp" -q > "$WORK/expbad.log" 2> "$WORK/expbad.err"; rc=$?
[ $rc -eq 1 ] || fail "a failed export exited $rc, expected 1: $(cat "$WORK/expbad.err")"
[ "$(lines "$WORK/expbad.err")" -le 3 ] || fail "more than 3 lines on stderr: $(cat "$WORK/expbad.err")"
grep -q 'cannot write .*no_such_folder/shell.stl' "$WORK/expbad.err" || fail "the failed export is not named: $(cat "$WORK/expbad.err")"
grep -q 'equilibrium residual' "$WORK/expbad.log" || fail "the solve did not run before the export failed"
snapshot "$WORK/exp" > "$WORK/after7"
cmp -s "$WORK/before7" "$WORK/after7" || fail "a failed export changed the result folder: $(diff "$WORK/before7" "$WORK/after7")"
ok "a failed export (missing folder) exits 1, the earlier result and its exports byte-identical"
# An export that would overwrite a result file is refused before the solve.
project dome_exp_clash projects/dome/project.json '{"method": "newton", "export": [{"format": "obj", "file": "./shell.obj"}]}'
"$FF" solve "$WORK/dome_exp_clash.json" -o "$WORK/exp" -q > "$WORK/clash.log" 2> "$WORK/clash.err"; rc=$?
[ $rc -eq 1 ] || fail "an export named shell.obj exited $rc, expected 1"
grep -q 'export\[0\] would write .*shell.obj, a file of the result' "$WORK/clash.err" || fail "clash message: $(cat "$WORK/clash.err")"
grep -q 'equilibrium residual' "$WORK/clash.log" && fail "the clash was found only after the solve"
snapshot "$WORK/exp" > "$WORK/after7b"
cmp -s "$WORK/before7" "$WORK/after7b" || fail "a refused export list changed the result folder"
ok "an export named like a result file is refused before the solve, folder untouched"
# The same new run without the bad export replaces every file, exports included.
project dome_exp_2 projects/dome/project.json "{\"method\": \"newton\", \"loads\": {\"uniform\": 2.0}, \"export\": $EXPORTS}"
"$FF" solve "$WORK/dome_exp_2.json" -o "$WORK/exp" -q > "$WORK/exp2.log" 2>&1 || fail "the doubled load does not solve: $(cat "$WORK/exp2.log")"
snapshot "$WORK/exp" > "$WORK/after7c"
[ "$(wc -l < "$WORK/after7c")" -eq 7 ] || fail "the folder holds other files: $(cat "$WORK/after7c")"
for f in shell.obj vertices.csv edges.csv report.json export.obj net_members.csv net_supports.csv; do
  b=$(grep " ./$f\$" "$WORK/before7" | cut -d' ' -f1); a=$(grep " ./$f\$" "$WORK/after7c" | cut -d' ' -f1)
  [ -n "$a" ] && [ "$a" != "$b" ] || fail "$f was not replaced by the new run"
done
ok "a run that succeeds replaces the result and its exports together"
echo "failed_solve_cli: all checks passed"
