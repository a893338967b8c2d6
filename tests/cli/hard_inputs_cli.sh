#!/usr/bin/env bash
# Legal but hard inputs must work (issue 8): a needle triangle with a 0.1 degree angle, plans at
# 1e-6 and 1e6 scale (heights scale linearly with the plan when the load per area scales as
# 1/scale; equilibrium residual still ~1e-10), collinear boundary vertices, a single free vertex
# (closed form z = load / sum of cotan stars), and disconnected pieces, each supported (solved
# piece by piece: both pieces give the single piece's heights).
# The ring disks (concentric rings zipped by angle) are not regular triangulations: no weights make
# every dual length positive, and the only compression-only weights are degenerate (w = |x|^2 - 1,
# every dual cell empty), so method ipopt must refuse them with that reason at every scale. Ipopt is
# checked on the same points re-triangulated by method flips (a regular triangulation), with
# point loads that make its l* >= 0 constraints active.
# Usage: bash hard_inputs_cli.sh /path/to/formfind /path/to/source
set -euo pipefail
FORMFIND=$(realpath "$1")
SRC=$(realpath "$2")
export FORMFIND SRC
exec python3 - <<'PY'
import csv, json, math, os, shutil, subprocess, sys, tempfile

formfind = os.environ["FORMFIND"]
work = tempfile.mkdtemp(prefix="ff_hard_inputs_")
failures = []
METHODS = ("newton", "flips", "ipopt")


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        failures.append(what)


def run(*args):
    p = subprocess.run([formfind] + list(args), capture_output=True, text=True, timeout=600)
    return p


def write_obj(path, V, F):
    with open(path, "w") as f:
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % tuple(v))
        for t in F:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def read_obj(path):
    V, F = [], []
    for line in open(path):
        t = line.split()
        if t and t[0] == "v":
            V.append([float(x) for x in t[1:4]])
        elif t and t[0] == "f":
            F.append([int(x.split("/")[0]) - 1 for x in t[1:4]])
    return V, F


def min_angle_deg(V, F):
    best = 180.0
    for f in F:
        for k in range(3):
            a, b, c = V[f[k]], V[f[(k + 1) % 3]], V[f[(k + 2) % 3]]
            u = [b[i] - a[i] for i in range(2)]
            w = [c[i] - a[i] for i in range(2)]
            ang = math.degrees(math.atan2(abs(u[0] * w[1] - u[1] * w[0]), u[0] * w[0] + u[1] * w[1]))
            best = min(best, ang)
    return best


def ring_disk(rings):
    """Disk from rings of angles (radians): rings[k] = list of angles of ring k+1 (radius (k+1)/len)."""
    V = [[0.0, 0.0, 0.0]]
    starts, angles = [], []
    for k, ring in enumerate(rings):
        r = (k + 1) / len(rings)
        ring = sorted(ring)
        starts.append(len(V))
        angles.append(ring)
        V += [[r * math.cos(a), r * math.sin(a), 0.0] for a in ring]
    F = []
    m = len(angles[0])
    F += [[0, starts[0] + i, starts[0] + (i + 1) % m] for i in range(m)]
    for k in range(len(rings) - 1):
        A, B = angles[k], angles[k + 1]
        a0, b0, ma, mb = starts[k], starts[k + 1], len(A), len(B)
        i = j = 0
        while i < ma or j < mb:
            ta = A[(i + 1) % ma] + (2 * math.pi if i + 1 >= ma else 0) if i < ma else 1e9
            tb = B[(j + 1) % mb] + (2 * math.pi if j + 1 >= mb else 0) if j < mb else 1e9
            if tb <= ta:
                F.append([a0 + i % ma, b0 + j, b0 + (j + 1) % mb]); j += 1
            else:
                F.append([a0 + i, b0 + j % mb, a0 + (i + 1) % ma]); i += 1
    return V, F


def solve(name, plan_V, plan_F, method, **project):
    d = os.path.join(work, name + "_" + method)
    os.makedirs(d, exist_ok=True)
    write_obj(os.path.join(d, "plan.obj"), plan_V, plan_F)
    p = {"plan": "plan.obj", "supports": "boundary", "loads": {"uniform": 1.0}, "method": method}
    p.update(project)
    json.dump(p, open(os.path.join(d, "project.json"), "w"))
    r = run("solve", os.path.join(d, "project.json"), "-o", os.path.join(d, "out"), "-q")
    rep = None
    if os.path.exists(os.path.join(d, "out", "report.json")):
        rep = json.load(open(os.path.join(d, "out", "report.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "out", "vertices.csv")))) if rep else []
    return r, rep, rows


NOT_REGULAR = "not a regular triangulation"


def refused_as_not_regular(label, r, rep):
    """Method ipopt on a non-regular plan: non-zero exit, the reason on stderr, not converged."""
    good = r.returncode != 0 and NOT_REGULAR in r.stderr and (rep is None or not rep["converged"])
    check(good, "%s is refused as not regular (exit %d: %s)" % (label, r.returncode, r.stderr.strip()[:160]))


def regular(name, V, F):
    """The same points re-triangulated by method flips: a regular (weighted Delaunay) triangulation."""
    r, rep, rows = solve(name + "_regular", V, F, "flips")
    check(r.returncode == 0, "flips re-triangulates %s (exit %d)" % (name, r.returncode))
    Vs, Fs = read_obj(os.path.join(work, name + "_regular_flips", "out", "shell.obj"))
    return [[x, y, 0.0] for x, y, _ in Vs], Fs


def solved_ok(label, r, rep, tol=1e-10):
    good = r.returncode == 0 and rep is not None and rep["converged"] and rep["equilibrium_residual"] <= tol
    detail = "exit %d" % r.returncode
    if rep is not None:
        detail += ", residual %.2e, min dual length %.2e" % (rep["equilibrium_residual"], rep["min_dual_length"])
    if r.returncode != 0:
        detail += ": " + r.stderr.strip()[:200]
    check(good, "%s (%s)" % (label, detail))
    return good


try:
    # --- a needle: one extra vertex 0.1 degree from another on the first ring ---
    n = 12
    rings = [[2 * math.pi * i / (n * k) for i in range(n * k)] for k in (1, 2, 3)]
    rings[0].append(math.radians(0.1))
    V, F = ring_disk(rings)
    ma = min_angle_deg(V, F)
    check(0.05 < ma <= 0.1 + 1e-9, "needle plan has its smallest angle at 0.1 degree (%.4f)" % ma)
    for m in ("newton", "flips"):
        r, rep, rows = solve("needle", V, F, m)
        solved_ok("needle plan, method %s (min angle %.3f deg)" % (m, ma), r, rep)
    r, rep, rows = solve("needle", V, F, "ipopt")
    refused_as_not_regular("needle ring plan, method ipopt", r, rep)
    Vr, Fr = regular("needle", V, F)
    mr = min_angle_deg(Vr, Fr)
    check(0.05 < mr <= 0.1 + 1e-9, "regular needle plan keeps a 0.1 degree angle (%.4f)" % mr)
    r, rep, rows = solve("needle_regular", Vr, Fr, "ipopt")
    solved_ok("regular needle plan, method ipopt (min angle %.3f deg)" % mr, r, rep)

    # --- scale: the same plan at 1e-6, 1 and 1e6; load per area 1/s so heights scale like s ---
    V1, F1 = ring_disk([[2 * math.pi * i / (n * k) for i in range(n * k)] for k in (1, 2, 3, 4)])
    Vreg, Freg = regular("scale", V1, F1)
    for m in METHODS:
        # ipopt on the regular plan, with point loads that make the l* >= 0 constraints active
        plan_V, plan_F = (Vreg, Freg) if m == "ipopt" else (V1, F1)
        point = lambda s: {"uniform": 1.0 / s, "point_loads": [{"vertex": 0, "load": 3.0 * s}, {"vertex": 20, "load": 2.0 * s}]}
        loads = point if m == "ipopt" else (lambda s: {"uniform": 1.0 / s})
        r1, rep1, rows1 = solve("scale1", plan_V, plan_F, m, loads=loads(1.0))
        if not solved_ok("plan at scale 1, method %s" % m, r1, rep1):
            continue
        if m == "ipopt":
            rn, repn, _ = solve("scale1", plan_V, plan_F, "newton", loads=loads(1.0))
            check(repn is not None and repn["min_dual_length"] < -1e-3 and rep1["min_dual_length"] >= -1e-12,
                  "ipopt's constraints are active on the scale plan (newton min l* %.2e, ipopt %.2e)" %
                  (repn["min_dual_length"] if repn else float("nan"), rep1["min_dual_length"]))
        z1 = [float(x["z"]) for x in rows1]
        zmax = max(abs(z) for z in z1)
        for s in (1e-6, 1e6):
            Vs = [[s * x, s * y, 0.0] for x, y, _ in plan_V]
            r, rep, rows = solve("scale%g" % s, Vs, plan_F, m, loads=loads(s))
            if not solved_ok("plan at scale %g, method %s" % (s, m), r, rep):
                continue
            err = max(abs(float(x["z"]) / s - z) for x, z in zip(rows, z1)) / zmax
            check(err <= 1e-9, "scale %g, %s: heights = scale x heights at scale 1 (rel. error %.1e)" % (s, m, err))
            check(abs(rep["H"] * s - rep1["H"]) <= 1e-9 * rep1["H"], "scale %g, %s: H x scale = H at scale 1 (H is per length; %.12g vs %.12g)" % (s, m, rep["H"] * s, rep1["H"]))
    for s in (1e-6, 1.0, 1e6):
        r, rep, rows = solve("ring%g" % s, [[s * x, s * y, 0.0] for x, y, _ in V1], F1, "ipopt", loads={"uniform": 1.0 / s})
        refused_as_not_regular("ring plan at scale %g, method ipopt" % s, r, rep)
    # the mesher at those scales: the same mesh up to the scale
    outline = {"outer": [[math.cos(2 * math.pi * k / 20), math.sin(2 * math.pi * k / 20)] for k in range(20)]}
    counts = {}
    for s in (1e-6, 1.0, 1e6):
        o = os.path.join(work, "outline_%g.json" % s)
        json.dump({"outer": [[s * x, s * y] for x, y in outline["outer"]]}, open(o, "w"))
        r = run("mesh-plan", o, "-o", os.path.join(work, "mesh_%g.obj" % s), "--max-edge", repr(0.1 * s))
        check(r.returncode == 0, "mesh-plan at scale %g (exit %d %s)" % (s, r.returncode, r.stderr.strip()[:200]))
        if r.returncode == 0:
            Vm, Fm = read_obj(os.path.join(work, "mesh_%g.obj" % s))
            counts[s] = len(Vm)
            check(min_angle_deg(Vm, Fm) >= 25 - 1e-6, "mesh-plan at scale %g: min angle >= 25 deg" % s)
    if len(counts) == 3:
        check(abs(counts[1e-6] - counts[1.0]) <= 0.02 * counts[1.0] and abs(counts[1e6] - counts[1.0]) <= 0.02 * counts[1.0],
              "mesh-plan vertex counts agree across scales within 2%% (%s)" % counts)

    # --- collinear boundary vertices: a square outline with 9 points on every side ---
    side = [i / 8 for i in range(8)]
    sq = [[t, 0] for t in side] + [[1, t] for t in side] + [[1 - t, 1] for t in side] + [[0, 1 - t] for t in side]
    o = os.path.join(work, "square.json")
    json.dump({"outer": sq}, open(o, "w"))
    r = run("mesh-plan", o, "-o", os.path.join(work, "square.obj"), "--max-edge", "0.08")
    check(r.returncode == 0, "mesh-plan of a square with collinear boundary points (exit %d %s)" % (r.returncode, r.stderr.strip()[:200]))
    if r.returncode == 0:
        Vq, Fq = read_obj(os.path.join(work, "square.obj"))
        for m in METHODS:
            r, rep, rows = solve("collinear", Vq, Fq, m)
            solved_ok("square with collinear boundary vertices, method %s" % m, r, rep)

    # --- a single free vertex: the centre of a square fan; z = load / (sum of stars = 4) ---
    Vc = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    Fc = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]
    for m in METHODS:
        r, rep, rows = solve("single", Vc, Fc, m)
        if solved_ok("single free vertex, method %s" % m, r, rep):
            z, load = float(rows[0]["z"]), float(rows[0]["load"])
            check(abs(z - load / 4) <= 1e-14 * max(1, load), "single free vertex, %s: z = load / 4 (%.17g vs %.17g)" % (m, z, load / 4))

    # --- disconnected pieces, each supported on its rim: solved piece by piece ---
    for m in METHODS:
        P_V, P_F = (Vreg, Freg) if m == "ipopt" else (V1, F1)
        Vd = P_V + [[x + 3.0, y, 0.0] for x, y, _ in P_V]
        Fd = P_F + [[a + len(P_V), b + len(P_V), c + len(P_V)] for a, b, c in P_F]
        r1, rep1, rows1 = solve("one_piece", P_V, P_F, m)
        r, rep, rows = solve("two_pieces", Vd, Fd, m)
        if solved_ok("two disjoint disks, method %s" % m, r, rep) and rep1 is not None:
            z = [float(x["z"]) for x in rows]
            z1 = [float(x["z"]) for x in rows1]
            err = max(max(abs(a - b), abs(c - b)) for a, c, b in zip(z[:len(P_V)], z[len(P_V):], z1))
            check(err <= 1e-12 * max(map(abs, z1)), "two disjoint disks, %s: each piece = the single disk (max dz %.1e)" % (m, err))
finally:
    shutil.rmtree(work, ignore_errors=True)

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
PY
