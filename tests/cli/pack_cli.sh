#!/usr/bin/env bash
# formfind pack / wellcenter end to end: a bad mesh of a spherical cap (vertices slid along the
# sphere, connectivity kept) packed onto a fine reference of the same cap; output files and the
# report checked against the mesh; failures (pins, bad input) exit non-zero with one clear line.
set -u
FF="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# cap.py RINGS JITTER SEED OUT: hexagonal-disk cap of the unit sphere (opening 1 rad), vertices
# slid by JITTER mean edge lengths along the sphere (boundary ones along the boundary circle).
cat > "$T/cap.py" <<'PY'
import math, random, sys
rings, jitter, seed, out = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
theta = 1.0
V = [(0.0, 0.0, 1.0)]; start = [0]
for k in range(1, rings + 1):
    start.append(len(V)); p = k * theta / rings
    for m in range(6 * k):
        a = 2 * math.pi * m / (6 * k)
        V.append((math.sin(p) * math.cos(a), math.sin(p) * math.sin(a), math.cos(p)))
def ring(k, i):
    return 0 if k == 0 else start[k] + i % (6 * k)
F = []
for k in range(1, rings + 1):
    for s in range(6):
        for t in range(k):
            a, b, c = ring(k, s * k + t), ring(k, s * k + t + 1), ring(k - 1, s * (k - 1) + t)
            F.append([a, b, c])
            if t < k - 1: F.append([c, b, ring(k - 1, s * (k - 1) + t + 1)])
def sub(u, v): return [u[0] - v[0], u[1] - v[1], u[2] - v[2]]
def cross(u, v): return [u[1]*v[2]-u[2]*v[1], u[2]*v[0]-u[0]*v[2], u[0]*v[1]-u[1]*v[0]]
for f in F:
    n = cross(sub(V[f[1]], V[f[0]]), sub(V[f[2]], V[f[0]]))
    if sum(n[i] * (V[f[0]][i] + V[f[1]][i] + V[f[2]][i]) for i in range(3)) < 0: f[1], f[2] = f[2], f[1]
edges = {(min(a, b), max(a, b)) for f in F for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
h = sum(math.dist(V[a], V[b]) for a, b in edges) / len(edges)
rnd = random.Random(seed)
W = []
for i, p in enumerate(V):
    if jitter > 0 and i >= start[rings]:
        rho = math.hypot(p[0], p[1]); az = math.atan2(p[1], p[0]) + rnd.uniform(-1, 1) * jitter * h / rho
        W.append((rho * math.cos(az), rho * math.sin(az), p[2]))
    elif jitter > 0:
        n = p; a = (1, 0, 0) if abs(n[0]) < 0.9 else (0, 1, 0)
        d = sum(a[i] * n[i] for i in range(3)); t1 = [a[i] - d * n[i] for i in range(3)]
        l = math.sqrt(sum(x * x for x in t1)); t1 = [x / l for x in t1]; t2 = cross(n, t1)
        phi = rnd.uniform(0, 2 * math.pi)
        q = [p[i] + jitter * h * (math.cos(phi) * t1[i] + math.sin(phi) * t2[i]) for i in range(3)]
        l = math.sqrt(sum(x * x for x in q)); W.append(tuple(x / l for x in q))
    else:
        W.append(p)
with open(out, "w") as o:
    for p in W: o.write("v %.17g %.17g %.17g\n" % p)
    for f in F: o.write("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))
PY
python3 "$T/cap.py" 6 0.25 7 "$T/bad.obj" || fail "cap generator"
python3 "$T/cap.py" 24 0 0 "$T/ref.obj" || fail "reference generator"

json() {  # json FILE KEY
  python3 -c "import json,sys; v=json.load(open(sys.argv[1]))[sys.argv[2]]; print(str(v).lower() if isinstance(v,bool) else v)" "$1" "$2"
}
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

# 1. degoes (default) packs the bad cap onto the reference.
out="$("$FF" pack "$T/bad.obj" --reference "$T/ref.obj" -o "$T/p1")" || fail "pack failed: $out"
echo "$out" | tail -1
for f in packed.obj spheres.csv report.json; do [[ -s "$T/p1/$f" ]] || fail "no $f"; done
[[ "$(grep -c '^v ' "$T/p1/packed.obj")" == "$(grep -c '^v ' "$T/bad.obj")" ]] || fail "vertex count changed"
diff <(grep '^f ' "$T/bad.obj" | awk '{print $2, $3, $4}' | sed 's|/[^ ]*||g') \
     <(grep '^f ' "$T/p1/packed.obj" | awk '{print $2, $3, $4}' | sed 's|/[^ ]*||g') > /dev/null || fail "faces changed"
[[ "$(head -1 "$T/p1/spheres.csv")" == "id,x,y,z,radius" ]] || fail "spheres.csv header"
[[ "$(($(wc -l < "$T/p1/spheres.csv") - 1))" == "$(grep -c '^v ' "$T/bad.obj")" ]] || fail "spheres.csv rows"
[[ "$(json "$T/p1/report.json" converged)" == "true" ]] || fail "not converged"
[[ "$(json "$T/p1/report.json" method)" == "degoes" ]] || fail "method"
lt "$(json "$T/p1/report.json" tangency_max)" 1e-8 || fail "tangency_max"
lt "$(json "$T/p1/report.json" hausdorff)" 1e-3 || fail "hausdorff"
[[ "$(json "$T/p1/report.json" folded_faces)" == "0" ]] || fail "folded faces"
lt 5 "$(json "$T/p1/report.json" min_angle_deg)" || fail "min angle"
for k in iterations energy tangency_rms seconds message; do json "$T/p1/report.json" "$k" > /dev/null || fail "report lacks $k"; done
# Sphere radii are the mean corner tangent lengths: on a packing r_i + r_j = l_ij for an edge.
python3 - "$T/p1/spheres.csv" "$T/p1/packed.obj" <<'PY' || fail "radii do not add up to edge lengths"
import csv, math, sys
r = [float(row["radius"]) for row in csv.DictReader(open(sys.argv[1]))]
V = [list(map(float, l.split()[1:4])) for l in open(sys.argv[2]) if l.startswith("v ")]
F = [[int(x.split("/")[0]) - 1 for x in l.split()[1:4]] for l in open(sys.argv[2]) if l.startswith("f ")]
err = max(abs(math.dist(V[a], V[b]) - r[a] - r[b]) for f in F for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])))
sys.exit(0 if err < 1e-7 else 1)
PY

# 2. The other methods and weightings run and describe their result honestly.
for args in "--method schiftner" "--weighting uniform" "--weighting current" "--weight-update alternate"; do
  "$FF" pack "$T/bad.obj" --reference "$T/ref.obj" $args -q -o "$T/p2" > /dev/null 2> "$T/err"
  rc=$?
  conv="$(json "$T/p2/report.json" converged)"
  { [[ $rc == 0 && $conv == true ]] || [[ $rc == 2 && $conv == false && -s "$T/err" ]]; } || fail "$args: rc $rc, converged $conv"
  echo "ok: $args -> rc $rc, tangency_max $(json "$T/p2/report.json" tangency_max)"
done

# 3. Pinning a third of the vertices: reported as a failure, with the reason.
pins="$(seq -s, 0 3 126)"
if "$FF" pack "$T/bad.obj" --reference "$T/ref.obj" --pin "$pins" --iterations 5 -q -o "$T/p3" > /dev/null 2> "$T/err"; then
  fail "pinned packing claimed success"
fi
grep -q "pin" "$T/err" || fail "pin failure message: $(cat "$T/err")"
[[ "$(json "$T/p3/report.json" converged)" == "false" ]] || fail "pinned report says converged"
echo "ok: $(cat "$T/err")"

# 4. Bad input: one clear line, exit 1, no output written.
expect_error() {  # expect_error NEEDLE ARGS...
  local needle="$1"; shift
  local msg rc
  msg="$("$FF" pack "$@" -o "$T/bad_out" 2>&1)"; rc=$?
  [[ $rc == 1 ]] || fail "exit $rc for $*: $msg"
  echo "$msg" | grep -qiF -- "$needle" || fail "expected '$needle' for $*, got: $msg"
  [[ "$(echo "$msg" | wc -l)" == 1 ]] || fail "more than one line: $msg"
  [[ ! -e "$T/bad_out/packed.obj" ]] || fail "output written on error: $*"
  echo "ok: $msg"
}
sed '5s/^v .*/v nan 0 1/' "$T/bad.obj" > "$T/nan.obj"
expect_error "" "$T/nan.obj" --reference "$T/ref.obj"
python3 "$T/cap.py" 3 0 0 "$T/tiny.obj"
awk '/^v /{print "v", $2*0.2, $3*0.2, 1 - (1 - $4)*0.04; next} {print}' "$T/tiny.obj" > "$T/patch.obj"
expect_error "does not cover" "$T/bad.obj" --reference "$T/patch.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n' > "$T/nonmanifold.obj"
expect_error "" "$T/nonmanifold.obj"
expect_error "" "$T/missing.obj"

# 5. wellcenter: dual vertices outside their triangles counted before and after.
"$FF" wellcenter "$T/bad.obj" --reference "$T/ref.obj" -o "$T/w" > "$T/wout" 2>&1
rc=$?
[[ $rc == 0 || $rc == 2 ]] || fail "wellcenter exit $rc: $(cat "$T/wout")"
cat "$T/wout" | tail -1
for f in wellcentered.obj weights.csv report.json; do [[ -s "$T/w/$f" ]] || fail "wellcenter: no $f"; done
before="$(json "$T/w/report.json" outside_before_circumcentric)"
after="$(json "$T/w/report.json" outside_after)"
[[ "$after" -le "$before" ]] || fail "wellcenter: outside $before -> $after"
echo "PASS"
