#!/usr/bin/env bash
# formfind operators against an independent NumPy implementation of the paper's formulas
# (Eq. 2 d_ij, Eq. 13 stars written with the angles directly, Eq. 5 dual areas), on meshes made
# here: a jittered planar grid with non-Delaunay triangles and a bumpy closed 3D surface.
set -euo pipefail
FF="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

/usr/bin/python3 - "$T" <<'PY'
import numpy as np, sys
T = sys.argv[1]
rng = np.random.default_rng(42)

def grid(n=9):
    V = [(i + rng.uniform(-.3, .3) * (0 < i < n - 1), j + rng.uniform(-.3, .3) * (0 < j < n - 1), 0.0)
         for j in range(n) for i in range(n)]
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i
            F += [(a, b, c), (a, c, d)] if (i + j) % 3 else [(a, b, d), (b, c, d)]
    return np.array(V), np.array(F)

def blob():
    # octahedron subdivided twice, projected to a bumpy radius
    V = [np.array(p, float) for p in [(1,0,0),(-1,0,0),(0,1,0),(0,-1,0),(0,0,1),(0,0,-1)]]
    F = [(0,2,4),(2,1,4),(1,3,4),(3,0,4),(2,0,5),(1,2,5),(3,1,5),(0,3,5)]
    for _ in range(2):
        mid = {}
        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                V.append((V[a] + V[b]) / 2); mid[k] = len(V) - 1
            return mid[k]
        G = []
        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            G += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        F = G
    V = np.array([v / np.linalg.norm(v) * (1 + 0.15 * np.sin(3 * v[0]) * np.cos(2 * v[1])) for v in V])
    return V, np.array(F)

for name, (V, F) in (("grid", grid()), ("blob", blob())):
    with open(f"{T}/{name}.obj", "w") as f:
        for v in V: f.write("v %.17g %.17g %.17g\n" % tuple(v))
        for t in F: f.write("f %d %d %d\n" % tuple(t + 1))
    # weights satisfying Eq. 8
    E = {}
    for t in F:
        for k in range(3):
            a, b = t[(k + 1) % 3], t[(k + 2) % 3]
            E.setdefault((min(a, b), max(a, b)), []).append((t[k], a, b))
    m = np.full(len(V), np.inf)
    for (a, b) in E:
        l2 = np.sum((V[a] - V[b]) ** 2); m[a] = min(m[a], l2); m[b] = min(m[b], l2)
    w = 0.4 * m * rng.uniform(-1, 1, len(V))
    np.savetxt(f"{T}/{name}_w.csv", np.column_stack([np.arange(len(V)), w]), fmt=["%d", "%.17g"],
               delimiter=",", header="id,weight", comments="")
    # Independent reference: Eq. 13 per edge and Eq. 5 per vertex.
    def cot(o, p, q):  # cotangent of the angle at o in triangle (o, p, q)
        u, v = V[p] - V[o], V[q] - V[o]
        return u @ v / np.linalg.norm(np.cross(u, v))
    L = np.zeros((len(V), len(V))); area = np.zeros(len(V)); stars = {}
    for (i, j), opp in E.items():
        l2 = np.sum((V[i] - V[j]) ** 2); s = 0.0
        for k, _, _ in opp:
            s += 0.5 * cot(k, i, j) + cot(j, k, i) / (2 * l2) * (w[i] - w[k]) + cot(i, j, k) / (2 * l2) * (w[j] - w[k])
        stars[(i, j)] = s
        L[i, j] -= s; L[j, i] -= s; L[i, i] += s; L[j, j] += s
        l = np.sqrt(l2); ls = s * l
        dij = (l2 + w[i] - w[j]) / (2 * l)
        area[i] += 0.5 * dij * ls; area[j] += 0.5 * (l - dij) * ls
    np.save(f"{T}/{name}_L.npy", L); np.save(f"{T}/{name}_area.npy", area)
    np.save(f"{T}/{name}_stars.npy", np.array([[i, j, s] for (i, j), s in sorted(stars.items())]))
PY

for name in grid blob; do
  "$FF" operators "$T/$name.obj" --weights "$T/${name}_w.csv" -o "$T/$name" > /dev/null
done

/usr/bin/python3 - "$T" <<'PY'
import numpy as np, sys
T = sys.argv[1]
for name in ("grid", "blob"):
    L = np.load(f"{T}/{name}_L.npy"); area = np.load(f"{T}/{name}_area.npy"); S = np.load(f"{T}/{name}_stars.npy")
    M = np.zeros_like(L)
    lines = [l for l in open(f"{T}/{name}/laplacian.mtx") if not l.startswith("%")]
    for l in lines[1:]:
        i, j, v = l.split(); M[int(i) - 1, int(j) - 1] += float(v)
    err = np.abs(M - L).max() / np.abs(L).max()
    assert err < 1e-9, (name, "laplacian", err)
    v = np.genfromtxt(f"{T}/{name}/vertices.csv", delimiter=",", names=True)
    err = np.abs(v["dual_area"] - area).max() / np.abs(area).max()
    assert err < 1e-9, (name, "dual areas", err)
    e = np.genfromtxt(f"{T}/{name}/edges.csv", delimiter=",", names=True)
    order = np.lexsort((e["j"], e["i"]))
    assert np.array_equal(e["i"][order], S[:, 0]) and np.array_equal(e["j"][order], S[:, 1])
    err = np.abs(e["star"][order] - S[:, 2]).max() / np.abs(S[:, 2]).max()
    assert err < 1e-9, (name, "stars", err)
    print(f"{name}: Laplacian, dual areas and stars agree with the independent Eq. 13 / Eq. 5 implementation")
PY
echo "operators_independent_cli: all checks passed"
