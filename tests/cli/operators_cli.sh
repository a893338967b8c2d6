#!/usr/bin/env bash
# End-to-end: formfind operators and formfind capacity, their files, and their bad-input errors.
set -euo pipefail
FF="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A planar mesh: a perturbed hexagonal patch of 19 vertices (two rings).
python3 - "$T/patch.obj" <<'PY'
import math, sys, random
random.seed(3)
pts = [(0.0, 0.0)]
for r, n in ((1.0, 6), (2.0, 12)):
    for k in range(n):
        a = 2 * math.pi * k / n + (0.2 if r > 1 else 0)
        pts.append((r * math.cos(a) + random.uniform(-.1, .1), r * math.sin(a) + random.uniform(-.1, .1)))
faces = [(0, 1 + k, 1 + (k + 1) % 6) for k in range(6)]
for k in range(6):
    a, b = 1 + k, 1 + (k + 1) % 6
    o0, o1, o2 = 7 + 2 * k, 7 + 2 * k + 1, 7 + (2 * k + 2) % 12
    faces += [(a, o0, o1), (a, o1, b), (b, o1, o2)]
with open(sys.argv[1], "w") as f:
    for x, y in pts: f.write(f"v {x:.17g} {y:.17g} 0\n")
    for a, b, c in faces: f.write(f"f {a+1} {b+1} {c+1}\n")
PY

"$FF" operators "$T/patch.obj" -o "$T/op0" > /dev/null
for f in laplacian.mtx vertices.csv edges.csv; do [ -s "$T/op0/$f" ] || fail "missing $f"; done
[ "$(head -1 "$T/op0/vertices.csv")" = "id,weight,dual_area" ] || fail "vertices.csv header"
[ "$(head -1 "$T/op0/edges.csv")" = "i,j,dual_length,star" ] || fail "edges.csv header"

python3 - "$T/op0" "$T/patch.obj" <<'PY'
import sys, csv
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/vertices.csv")))
assert len(rows) == 19, len(rows)
area = 0.0
V = [tuple(map(float, l.split()[1:3])) for l in open(sys.argv[2]) if l.startswith("v ")]
F = [tuple(int(t) - 1 for t in l.split()[1:]) for l in open(sys.argv[2]) if l.startswith("f ")]
for a, b, c in F:
    area += 0.5 * ((V[b][0]-V[a][0])*(V[c][1]-V[a][1]) - (V[c][0]-V[a][0])*(V[b][1]-V[a][1]))
s = sum(float(r["dual_area"]) for r in rows)
assert abs(s - area) < 1e-12 * area, (s, area)
edges = list(csv.DictReader(open(d + "/edges.csv")))
assert len(edges) == 19 + len(F) - 1, len(edges)   # Euler: E = V + F - 1 for a disk
assert all(int(e["i"]) < int(e["j"]) for e in edges)
lines = [l for l in open(d + "/laplacian.mtx") if not l.startswith("%")]
n, m, nnz = map(int, lines[0].split())
assert n == m == 19 and nnz == len(lines) - 1 == 19 + 2 * len(edges)
rowsum = [0.0] * n
for l in lines[1:]:
    i, j, v = l.split(); rowsum[int(i) - 1] += float(v)
assert max(abs(r) for r in rowsum) < 1e-12
PY

# Capacity round trip through the CLI: weights -> their dual areas -> capacity -> same weights.
python3 - "$T" <<'PY'
import sys, random
random.seed(5)
with open(sys.argv[1] + "/w.csv", "w") as f:
    f.write("id,weight\n")
    for i in range(19): f.write(f"{i},{random.uniform(-0.05, 0.05):.17g}\n")
PY
"$FF" operators "$T/patch.obj" --weights "$T/w.csv" -o "$T/opw" > /dev/null
python3 - "$T" <<'PY'
import sys, csv
rows = list(csv.DictReader(open(sys.argv[1] + "/opw/vertices.csv")))
total = sum(float(r["dual_area"]) for r in rows)
with open(sys.argv[1] + "/targets.csv", "w") as f:
    f.write("id,target_dual_area\n")
    for r in rows: f.write(f'{r["id"]},{r["dual_area"]}\n')
PY
"$FF" capacity "$T/patch.obj" --targets "$T/targets.csv" -o "$T/cap" > "$T/cap.log"
python3 - "$T" <<'PY'
import sys, csv, json
d = sys.argv[1]
w0 = [float(r["weight"]) for r in csv.DictReader(open(d + "/w.csv"))]
mean = sum(w0) / len(w0); w0 = [w - mean for w in w0]
w = [float(r["weight"]) for r in csv.DictReader(open(d + "/cap/vertices.csv"))]
err = max(abs(a - b) for a, b in zip(w, w0)) / max(abs(a) for a in w0)
assert err < 1e-9, err
rep = json.load(open(d + "/cap/report.json"))
for k in ("iterations", "max_abs_area_error", "seconds"): assert k in rep, k
assert rep["converged"] and rep["max_abs_area_error"] < 1e-12
PY

# Bad inputs: non-zero exit, one line on stderr, nothing written into the output folder.
expect_error() {  # expect_error WORD args...
  local word="$1"; shift
  rm -rf "$T/bad"
  if "$FF" "$@" -o "$T/bad" > /dev/null 2> "$T/err"; then fail "expected failure: $*"; fi
  [ "$(wc -l < "$T/err")" -eq 1 ] || { cat "$T/err"; fail "expected one line for: $*"; }
  grep -qi -- "$word" "$T/err" || { cat "$T/err"; fail "expected '$word' in the error of: $*"; }
  [ ! -e "$T/bad" ] || [ -z "$(ls -A "$T/bad")" ] || fail "wrote into the output folder: $*"
}
expect_error "no such\|not found\|cannot open\|does not exist" operators "$T/missing.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n' > "$T/nonmanifold.obj"
expect_error "manifold" operators "$T/nonmanifold.obj"
head -5 "$T/w.csv" > "$T/short.csv"
expect_error "vertex" operators "$T/patch.obj" --weights "$T/short.csv"
sed 's/^3,/33,/' "$T/w.csv" > "$T/badid.csv"
expect_error "33" operators "$T/patch.obj" --weights "$T/badid.csv"
sed 's/^4,.*/4,nan/' "$T/w.csv" > "$T/nan.csv"
expect_error "nan\|number" operators "$T/patch.obj" --weights "$T/nan.csv"
sed 's/^0,\(.*\)/0,1\1/' "$T/targets.csv" > "$T/badsum.csv"
expect_error "area" capacity "$T/patch.obj" --targets "$T/badsum.csv"
echo "operators_cli: all checks passed"
