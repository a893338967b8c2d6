#!/usr/bin/env python3
"""Tests of the formfinding Python module: run by CTest as
   bindings_test.py SOURCE_DIR OUT_DIR   (PYTHONPATH = the folder holding the built module)."""
import os
import sys

import numpy as np

import formfinding

src, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
dome = os.path.join(src, "projects", "dome", "project.json")
coarse = {"plan": {"outline": "outline.json", "max_edge": 0.8}, "method": "newton"}
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# Project object, path and dict inputs give the same shell.
p = formfinding.load_project(dome)
check(p.name == "dome" and isinstance(p.to_dict(), dict), "load_project gives a Project with to_dict()")
a = formfinding.solve(p, overrides=coarse)
b = formfinding.solve(dome, overrides=coarse)
d = p.to_dict()
d.update(coarse)
c = formfinding.solve(d, base_dir=os.path.dirname(dome))
check(np.array_equal(a["heights"], b["heights"]) and np.array_equal(a["heights"], c["heights"]),
      "Project, path and dict (with base_dir) give identical heights")

# Shapes and dtypes.
nv, ne, nf = len(a["heights"]), len(a["force_densities"]), len(a["faces"])
check(a["positions"].shape == (nv, 3) and a["edges"].shape == (ne, 2) and a["faces"].shape == (nf, 3),
      f"array shapes (#V={nv}, #E={ne}, #F={nf})")
check(a["support"].dtype == np.bool_ and a["support"].any() and not a["support"].all(), "support is a bool mask")
check(nv - ne + nf == 1, "Euler characteristic of the disk plan is 1")
check(np.allclose(a["positions"][:, 2], a["heights"], rtol=0, atol=0), "positions z are the heights")

# Equilibrium from arrays, and the report's residual agrees.
i, j = a["edges"][:, 0], a["edges"][:, 1]
z, q, rho, free = a["heights"], a["force_densities"], a["loads"], ~a["support"]
s = np.zeros(nv)
np.add.at(s, i, q * (z[i] - z[j]))
np.add.at(s, j, q * (z[j] - z[i]))
res = np.abs(s[free] - rho[free]).max() / rho.max()
check(res < 1e-10, f"vertical equilibrium from arrays {res:.2e}")
check(abs(res - a["report"]["equilibrium_residual"]) < 1e-12, "report equilibrium_residual matches the arrays")
check(np.all(a["axial_forces"] == q * np.linalg.norm(a["positions"][i] - a["positions"][j], axis=1)) or
      np.allclose(a["axial_forces"], q * np.linalg.norm(a["positions"][i] - a["positions"][j], axis=1), rtol=1e-12),
      "axial force = q * 3D length")

# Errors are RuntimeError with the library's message.
try:
    formfinding.solve(p, overrides={"loads": {"unifrom": 1}})
    check(False, "a misspelt key raises")
except RuntimeError as e:
    check("unifrom" in str(e), f"a misspelt key raises naming it: {e}")
try:
    formfinding.solve(p, overrides=dict(coarse, H=0.2))
    check(False, "an infeasible H raises")
except RuntimeError as e:
    check("infeasible" in str(e), f"an infeasible H raises: {str(e)[:80]}")
# A weight solver that fails returns its best iterate, marked not converged, written whole.
capped_dir = os.path.join(out, "capped")
c = formfinding.solve(p, overrides=dict(coarse, max_iterations=1), output_dir=capped_dir)
check(c["report"]["converged"] is False and c["report"]["failure"] == "iteration_limit" and
      "max_iterations" in c["report"]["message"] and c["report"]["equilibrium_residual"] < 1e-10 and
      np.all(np.isfinite(c["heights"])) and os.path.isfile(os.path.join(capped_dir, "report.json")),
      "an iteration cap returns the best iterate with converged False (not a RuntimeError)")

# Result folder and export.
folder = os.path.join(out, "dome")
r = formfinding.solve(p, overrides=coarse, output_dir=folder)
check(all(os.path.exists(os.path.join(folder, f)) for f in ("shell.obj", "vertices.csv", "edges.csv", "report.json")),
      "solve(output_dir=...) writes the result folder")
formfinding.export(folder, "csv", os.path.join(out, "dome.csv"))
members = np.genfromtxt(os.path.join(out, "dome_members.csv"), delimiter=",", names=True)
check(len(members) == ne, f"export csv writes one member per edge ({len(members)})")
formfinding.export(folder, "obj", os.path.join(out, "dome.obj"))
V = np.array([[float(t) for t in l.split()[1:4]] for l in open(os.path.join(out, "dome.obj")) if l.startswith("v ")])
check(np.abs(V - r["positions"]).max() < 1e-12, "exported OBJ vertices equal the positions")

# Fit: the shell nearest to a target, in exact equilibrium; the target is not the result.
fit_project = os.path.join(src, "projects", "fit_dome", "project.json")
coarse_fit = {"plan": {"outline": "outline.json", "max_edge": 1.0}}
f = formfinding.fit(fit_project, overrides=coarse_fit)
rep = f["report"]
check(rep["fit"]["converged"] and rep["equilibrium_residual"] <= 1e-12, "fit: converged, residual <= 1e-12")
check(np.allclose(f["deviation"], f["heights"] - f["target"], rtol=0, atol=1e-12), "fit: deviation = heights - target")
check(abs(np.abs(f["deviation"]).max() - rep["fit"]["deviation"]["max"]) <= 1e-12, "fit: max deviation as reported")
check((f["dual_lengths"][~(f["support"][f["edges"][:, 0]] & f["support"][f["edges"][:, 1]])] >= -1e-12).all(),
      "fit: compression-only (every dual length with a free endpoint >= 0)")
fit_dir = os.path.join(out, "fit")
g = formfinding.fit(fit_project, overrides=coarse_fit, output_dir=fit_dir, refine=False)
check(os.path.exists(os.path.join(fit_dir, "report.json")) and g["output_dir"] == fit_dir, "fit(output_dir=...) writes the folder")
check(g["report"]["fit"]["refined"]["iterations"] == 0, "fit(refine=False) runs only the first step")
try:
    formfinding.fit(dome, overrides=coarse)
    check(False, "fit of a project without a target raises")
except RuntimeError as e:
    check("target" in str(e), f"fit without a target raises RuntimeError naming it ({e})")

# Packing of the shell on itself: tangency improves, vertices stay on the shell.
k = formfinding.pack(r, {"method": "degoes", "iterations": 5, "max_seconds": 60})
check(k["positions"].shape == r["positions"].shape and k["radii"].shape == (nv,) and (k["radii"] > 0).all(),
      "pack returns positions and positive radii per vertex")
check(k["report"]["hausdorff"] < 1e-2, f"packed vertices stay near the shell (hausdorff {k['report']['hausdorff']:.2e})")


def tangency(X, F):
    """Max over vertices of the spread of corner tangent lengths / mean edge length (tangency.h)."""
    L = np.stack([np.linalg.norm(X[F[:, (c + 1) % 3]] - X[F[:, (c + 2) % 3]], axis=1) for c in range(3)], axis=1)
    t = L.sum(axis=1, keepdims=True) / 2 - L  # corner c: half perimeter - opposite edge
    lo = np.full(len(X), np.inf)
    hi = np.full(len(X), -np.inf)
    np.minimum.at(lo, F.ravel(), t.ravel())
    np.maximum.at(hi, F.ravel(), t.ravel())
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return (hi - lo).max() / np.linalg.norm(X[E[:, 0]] - X[E[:, 1]], axis=1).mean()


t0, t1 = tangency(r["positions"], r["faces"]), tangency(k["positions"], k["faces"])
check(t1 < 1e-3 * t0, f"packing makes incircles touch: tangency {t0:.2e} -> {t1:.2e} (from the arrays)")
check(abs(t1 - k["report"]["tangency_max"]) <= 1e-9 * max(t0, 1), "report tangency_max matches the arrays")
print("pack report:", {x: k["report"][x] for x in ("converged", "iterations", "tangency_max", "seconds")})
check(k["report"]["solver"] == "gauss-newton" and k["report"]["iterations"] <= 5 and not k["report"]["cancelled"],
      "the pack report is formfind pack's, with the options as named")
try:
    formfinding.pack(r, {"metod": "degoes"})
    check(False, "an unknown pack option raises")
except RuntimeError as e:
    check("metod" in str(e) and "iterations" in str(e), "an unknown pack option raises naming it and the known keys")
for bad in ({"iterations": 1e300}, {"iterations": 2.5}, {"iterations": 10**20}, {"pins": [2**40]}, {"method": 3}):
    try:
        formfinding.pack(r, bad)
        check(False, f"pack option {bad} raises")
    except RuntimeError as e:
        key = next(iter(bad))
        check(f"packing.{key}" in str(e), f"pack option {bad} raises naming packing.{key}: {e}")

# Session: warm re-solves of one plan give the cold shell; another plan starts cold.
session = formfinding.Session()
first = session.solve(p, overrides=coarse)
check(not first["warm"] and not session.last_was_warm, "Session: the first solve is cold")
H = first["report"]["H"]
warm = session.solve(p, overrides=dict(coarse, H=1.05 * H))
cold = formfinding.solve(p, overrides=dict(coarse, H=1.05 * H))
dz = np.abs(warm["heights"] - cold["heights"]).max() / np.abs(cold["heights"]).max()
check(warm["warm"] and warm["report"]["converged"] and dz < 1e-10,
      f"Session: H + 5% warm ({warm['report']['iterations']} Newton steps, cold {cold['report']['iterations']}), "
      f"heights as cold to {dz:.1e}")
finer = session.solve(p, overrides=dict(coarse, plan={"outline": "outline.json", "max_edge": 0.7}))
check(not finer["warm"], "Session: another mesh of the plan starts cold")
session.reset()
check(not session.solve(p, overrides=coarse)["warm"], "Session: reset() makes the next solve cold")

# The force diagram of a vault with free edges in DXF, with its chains' dual points.
vault_dir = os.path.join(out, "vault")
formfinding.solve(os.path.join(src, "projects", "cross_vault", "project.json"), output_dir=vault_dir)
formfinding.export(vault_dir, "dxf", os.path.join(vault_dir, "force.dxf"), force_diagram=True)
dxf = open(os.path.join(vault_dir, "force.dxf")).read().split("\n")
points = sum(1 for k in range(len(dxf) - 3) if dxf[k].strip() == "POINT" and "FORCE_POINTS" in dxf[k + 1:k + 8])
check(points == 4, f"export(force_diagram=True): the 4 chains' dual points on FORCE_POINTS ({points})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
