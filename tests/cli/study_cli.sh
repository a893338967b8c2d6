#!/usr/bin/env bash
# End-to-end test of `formfind study` on the bundled study (projects/study/study.json):
#  - every summary row equals a single `formfind solve` run of the same case (the merged project
#    is built here independently, with python's own deep merge; numbers to 1e-12 relative);
#  - the infeasible case is recorded as failed, every other case converges;
#  - two shards merged equal the unsharded summary (ignoring seconds);
#  - a re-run skips completed cases (log says skipped, files' mtimes unchanged);
#  - summary.svg exists and is well-formed XML; bad study files and merge conflicts exit non-zero.
# Usage: bash study_cli.sh /path/to/formfind /path/to/source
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
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
STUDY=$SRC/projects/study/study.json

# 1. The full study.
start=$(date +%s.%N)
"$FF" study "$STUDY" -o "$WORK/full" --jobs 2 > "$WORK/full.log" 2>&1
rc=$?
end=$(date +%s.%N)
cat "$WORK/full.log"
echo "study wall time (2 jobs): $("$PY" -c "print(round($end - $start, 3))") s"
check "study exits 0 although a case failed" test $rc -eq 0
check "log says one case failed" grep -q "1 failed" "$WORK/full.log"
check "summary.csv, summary.json, summary.svg written" test -s "$WORK/full/summary.csv" -a -s "$WORK/full/summary.json" -a -s "$WORK/full/summary.svg"

# 2. Every row against a single `formfind solve` of the same case.
"$PY" - "$STUDY" "$WORK/projects" > "$WORK/cases.txt" <<'PY'
import itertools, json, os, sys
study_path, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
study = json.load(open(study_path))
base_path = os.path.normpath(os.path.join(os.path.dirname(study_path), study["base"]))
base_dir = os.path.dirname(base_path)
def merge(a, b):
    a = dict(a)
    for k, v in b.items():
        a[k] = merge(a[k], v) if isinstance(v, dict) and isinstance(a.get(k), dict) else v
    return a
def name_part(s):
    return "".join(c if c.isalnum() or c in ".+-" else "-" for c in s)
def text(v):
    return v if isinstance(v, str) else ("%.15g" % v if isinstance(v, float) else json.dumps(v))
cases = [(c["name"], c.get("overrides", {})) for c in study.get("cases", [])]
keys = list(study.get("sweep", {}))
for values in itertools.product(*(study["sweep"][k] for k in keys)):
    o, name = {}, []
    for k, v in zip(keys, values):
        node = o
        parts = k.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = v
        name.append(name_part(k) + "-" + name_part(text(v)))
    cases.append(("_".join(name), o))
base = json.load(open(base_path))
for name, o in cases:
    p = merge(merge(base, study.get("overrides", {})), o)
    # absolute paths, so the project can live anywhere
    if isinstance(p["plan"], str):
        p["plan"] = os.path.join(base_dir, p["plan"])
    else:
        p["plan"]["outline"] = os.path.join(base_dir, p["plan"]["outline"])
    json.dump(p, open(os.path.join(out, name + ".json"), "w"), indent=1)
    print(name)
PY
check "the study has >= 6 cases" test "$(wc -l < "$WORK/cases.txt")" -ge 6
check "summary has one row per case" test "$(($(wc -l < "$WORK/full/summary.csv") - 1))" -eq "$(wc -l < "$WORK/cases.txt")"
while read -r name; do
  "$FF" solve "$WORK/projects/$name.json" -o "$WORK/single/$name" -q > "$WORK/single-$name.log" 2>&1
  echo "$?" > "$WORK/single-$name.rc"
done < "$WORK/cases.txt"
"$PY" - "$WORK" <<'PY' > "$WORK/compare.log" 2>&1
import csv, json, math, os, sys
work = sys.argv[1]
rows = {r["case"]: r for r in csv.DictReader(open(os.path.join(work, "full", "summary.csv")))}
names = [l.strip() for l in open(os.path.join(work, "cases.txt")) if l.strip()]
bad = 0
def close(a, b, what, name):
    global bad
    a, b = float(a), float(b)
    if abs(a - b) > 1e-12 * max(abs(a), abs(b)) and not (what == "equilibrium_residual" and abs(a - b) < 1e-13):
        print(f"FAIL {name}: {what} study {a!r} != solve {b!r}")
        bad += 1
failed = converged = 0
for name in names:
    row = rows[name]
    rc = int(open(os.path.join(work, f"single-{name}.rc")).read())
    folder = os.path.join(work, "single", name)
    if rc == 1:  # solve refused the case: the study must record it as failed, with the same message
        failed += 1
        log = open(os.path.join(work, f"single-{name}.log")).read()
        if row["converged"] != "false" or not row["error"] or row["error"] not in log:
            print(f"FAIL {name}: solve failed ({log.strip()}) but the study row is {row}")
            bad += 1
        continue
    rep = json.load(open(os.path.join(folder, "report.json")))
    converged += rep["converged"]
    if row["converged"] != ("true" if rep["converged"] else "false") or row["method"] != rep["method"]:
        print(f"FAIL {name}: converged/method differ: {row['converged']} {row['method']} vs {rep['converged']} {rep['method']}")
        bad += 1
    for k in ("H", "max_height", "min_dual_length", "equilibrium_residual", "total_load", "total_reaction"):
        close(row[k], rep[k], k, name)
    axial = max(float(e["axial_force"]) for e in csv.DictReader(open(os.path.join(folder, "edges.csv"))))
    close(row["max_axial_force"], axial, "max_axial_force", name)
    # the case folder holds the same shell
    a = open(os.path.join(work, "full", "cases", name, "shell.obj")).read().splitlines()[1:]
    b = open(os.path.join(folder, "shell.obj")).read().splitlines()[1:]
    if a != b:
        print(f"FAIL {name}: shell.obj differs from formfind solve's")
        bad += 1
print(f"{len(names)} cases compared: {converged} converged, {failed} refused by solve; {bad} mismatch(es)")
sys.exit(1 if bad or failed != 1 or converged != len(names) - 1 else 0)
PY
rc=$?
cat "$WORK/compare.log"
check "summary rows equal single formfind solve runs (1e-12 relative); one infeasible case failed, the rest converged" test $rc -eq 0
check "the infeasible case's row says infeasible" grep -q '^infeasible_H,.*,false,.*infeasible' "$WORK/full/summary.csv"

# 3. Shards merged equal the unsharded summary (ignoring seconds).
"$FF" study "$STUDY" -o "$WORK/s0" --shard 0/2 --jobs 1 > "$WORK/s0.log" 2>&1
rc0=$?
"$FF" study "$STUDY" -o "$WORK/s1" --shard 1/2 --jobs 1 > "$WORK/s1.log" 2>&1
rc1=$?
check "both shards exit 0" test $rc0 -eq 0 -a $rc1 -eq 0
check "shard 0/2 ran only its cases" test "$(($(wc -l < "$WORK/s0/summary.csv") - 1))" -eq $((($(wc -l < "$WORK/cases.txt") + 1) / 2))
"$FF" study --merge "$WORK/s0" "$WORK/s1" -o "$WORK/merged" > "$WORK/merge.log" 2>&1
check "merge exits 0" test $? -eq 0
cat "$WORK/merge.log"
strip_seconds() {  # summary.csv without its seconds column
  "$PY" -c 'import csv,sys
r=list(csv.reader(open(sys.argv[1]))); k=r[0].index("seconds")
w=csv.writer(sys.stdout)
for row in r: w.writerow(row[:k]+row[k+1:])' "$1"
}
check "merged shards equal the unsharded summary (ignoring seconds)" diff <(strip_seconds "$WORK/full/summary.csv") <(strip_seconds "$WORK/merged/summary.csv")
check "merged folder has every case folder" test "$(ls "$WORK/merged/cases" | wc -l)" -eq "$(wc -l < "$WORK/cases.txt")"
check "merged case files equal the unsharded ones" diff "$WORK/full/cases/rise-2_loads.uniform-2/vertices.csv" "$WORK/merged/cases/rise-2_loads.uniform-2/vertices.csv"
# merging a folder that disagrees is refused
cp -r "$WORK/s1" "$WORK/s1bad"
sed -i 's/"max_height": \([0-9]\)/"max_height": 9\1/' "$WORK/s1bad/summary.json"
"$FF" study --merge "$WORK/s1" "$WORK/s1bad" -o "$WORK/merged-bad" > "$WORK/merge-bad.log" 2>&1
check "merging conflicting duplicates exits non-zero" test $? -ne 0
check "the conflict message names the case" grep -q 'differs between' "$WORK/merge-bad.log"

# 4. A re-run skips completed cases and leaves their files untouched.
stat -c '%n %Y.%y' "$WORK"/full/cases/*/* | sort > "$WORK/mtimes-before"
sleep 1
"$FF" study "$STUDY" -o "$WORK/full" --jobs 2 > "$WORK/rerun.log" 2>&1
check "re-run exits 0" test $? -eq 0
cat "$WORK/rerun.log" | tail -3
n=$(($(wc -l < "$WORK/cases.txt") - 1))
check "re-run log says $n cases skipped" grep -q "$n skipped" "$WORK/rerun.log"
check "each converged case is listed as skipped" test "$(grep -c 'skipped (complete' "$WORK/rerun.log")" -eq $n
stat -c '%n %Y.%y' "$WORK"/full/cases/*/* | sort > "$WORK/mtimes-after"
check "skipped cases' files keep their mtimes" diff <(grep -v infeasible_H "$WORK/mtimes-before") <(grep -v infeasible_H "$WORK/mtimes-after")
# a damaged case is run again
rm "$WORK/full/cases/rise-1_loads.uniform-1/edges.csv"
"$FF" study "$STUDY" -o "$WORK/full" --jobs 2 > "$WORK/rerun2.log" 2>&1
check "a case with a missing file is solved again" grep -q 'rise-1_loads.uniform-1 *converged' "$WORK/rerun2.log"
check "and its folder is complete again" test -s "$WORK/full/cases/rise-1_loads.uniform-1/edges.csv"

# 5. summary.svg is well-formed XML with the four panels and a legend.
check "summary.svg is well-formed SVG with 4 panels and a legend" "$PY" -c '
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
assert r.tag == ns + "svg", r.tag
ids = [g.get("id") for g in r.iter(ns + "g") if g.get("class") == "panel"]
assert ids == ["max_height", "min_dual_length", "max_axial_force", "equilibrium_residual"], ids
texts = [t.text for t in r.iter(ns + "text")]
assert "loads.uniform = 1" in texts and "loads.uniform = 2" in texts, texts
assert len(list(r.iter(ns + "path"))) >= 8
' "$WORK/full/summary.svg"

# 6. Bad study files exit non-zero with a one-line message naming the problem.
printf '%s' '{"base": "'"$SRC"'/projects/dome/project.json", "sweep": {"rise": [1]}, "caes": []}' > "$WORK/bad1.json"
"$FF" study "$WORK/bad1.json" -o "$WORK/bad1" > "$WORK/bad1.log" 2>&1
check "unknown study key exits non-zero" test $? -ne 0
check "and names the key" grep -q '"caes"' "$WORK/bad1.log"
printf '%s' '{"sweep": {"rise": [1]}}' > "$WORK/bad2.json"
"$FF" study "$WORK/bad2.json" -o "$WORK/bad2" > "$WORK/bad2.log" 2>&1
check "a study without base exits non-zero" test $? -ne 0
printf '%s' '{"base": "'"$SRC"'/projects/dome/project.json", "sweep": {"rise": []}}' > "$WORK/bad3.json"
"$FF" study "$WORK/bad3.json" -o "$WORK/bad3" > "$WORK/bad3.log" 2>&1
check "an empty sweep list exits non-zero" test $? -ne 0
"$FF" study "$STUDY" -o "$WORK/bad4" --shard 2/2 > "$WORK/bad4.log" 2>&1
check "--shard 2/2 exits non-zero" test $? -ne 0
printf '%s' '{"base": "'"$SRC"'/projects/dome/project.json", "overrides": {"plan": {"outline": "outline.json", "max_edge": 0.8}}, "cases": [{"name": "typo", "overrides": {"loads": {"unifrom": 1}}}, {"name": "ok", "overrides": {"method": "newton"}}]}' > "$WORK/iso.json"
"$FF" study "$WORK/iso.json" -o "$WORK/iso" > "$WORK/iso.log" 2>&1
check "a case with a bad project key fails alone (exit 0, 1 failed, 1 converged)" grep -q "1 converged, 0 not converged, 1 failed" "$WORK/iso.log"
check "its error names the key" grep -q 'unifrom' "$WORK/iso/summary.csv"

exit $fail
