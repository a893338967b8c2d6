#!/usr/bin/env python3
"""A load-case study as a Python script, with the formfinding module (python/ bindings).

Solves the dome project (on a coarse plan meshed from its outline) under a sweep of load cases,
checks the equilibrium of every shell from the arrays it gets back (not from the report):

    at every free vertex i:   sum_j q_ij (z_i - z_j) = rho_i     (vertical)
                              sum_j q_ij (x_i - x_j) = 0        (horizontal, x and y)
    and the support reactions carry the total load,

to 1e-9 of the largest vertex load, and prints a table. Exits non-zero when a check fails.

    PYTHONPATH=build/python python3 projects/study.py [--out DIR]

With --out, each case's result folder is written to DIR/NAME and exported to DIR/NAME/shell.ply.
"""
import argparse
import os
import sys

import numpy as np

import formfinding

HERE = os.path.dirname(os.path.abspath(__file__))
TOLERANCE = 1e-9

# Common to all cases: a coarse plan of the dome (412 vertices), plain Newton.
COMMON = {"plan": {"outline": "outline.json", "max_edge": 0.6}, "method": "newton"}
# The load cases: uniform intensities, a point load on top of the uniform one, and a target rise.
CASES = [(f"uniform-{q:g}", {"loads": {"uniform": q}}) for q in (0.5, 1.0, 2.0, 4.0)]
CASES += [
    ("uniform-1+point-10", {"loads": {"uniform": 1.0, "point_loads": [{"vertex": 200, "load": 10.0}]}}),
    ("uniform-2-rise-1.5", {"loads": {"uniform": 2.0}, "rise": 1.5}),
]


def merge(a, b):
    out = dict(a)
    for k, v in b.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def equilibrium_errors(r):
    """Max vertical and horizontal residuals at free vertices, / max load; reaction balance."""
    X = r["positions"]
    E = r["edges"]
    q = r["force_densities"]
    rho = r["loads"]
    free = ~r["support"]
    i, j = E[:, 0], E[:, 1]
    d = X[i] - X[j]  # #E x 3, x_i - x_j
    f = q[:, None] * d  # force of edge ij on vertex i, up to sign
    s = np.zeros_like(X)
    np.add.at(s, i, f)
    np.add.at(s, j, -f)
    scale = rho.max()
    vertical = np.abs(s[free, 2] - rho[free]).max() / scale
    horizontal = np.abs(s[free, :2]).max() / scale
    reaction = abs(r["reactions"][:, 2].sum() - rho.sum()) / rho.sum()
    return vertical, horizontal, reaction


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", help="write each case's result folder (and a PLY export) under this folder")
    args = ap.parse_args()

    project = formfinding.load_project(os.path.join(HERE, "dome", "project.json"))
    header = f"{'case':<22} {'H':>8} {'max z':>8} {'max N':>8} {'load':>9} {'vert. res':>10} {'horiz. res':>10} {'reaction':>9}"
    print(header)
    print("-" * len(header))
    failures = []
    for name, overrides in CASES:
        out = os.path.join(args.out, name) if args.out else None
        r = formfinding.solve(project, overrides=merge(COMMON, overrides), output_dir=out)
        rep = r["report"]
        v, h, reaction = equilibrium_errors(r)
        print(f"{name:<22} {rep['H']:8.4f} {r['heights'].max():8.4f} {r['axial_forces'].max():8.4f} "
              f"{rep['total_load']:9.3f} {v:10.2e} {h:10.2e} {reaction:9.1e}")
        if not rep["converged"]:
            failures.append(f"{name}: not converged: {rep['message']}")
        if not (v <= TOLERANCE and h <= TOLERANCE and reaction <= TOLERANCE):
            failures.append(f"{name}: equilibrium residuals {v:.3e} (vertical) {h:.3e} (horizontal) "
                            f"{reaction:.3e} (reactions) exceed {TOLERANCE:g}")
        if "rise" in overrides and abs(rep["max_height"] - overrides["rise"]) > 1e-9 * overrides["rise"]:
            failures.append(f"{name}: max height {rep['max_height']} is not the rise {overrides['rise']}")
        if out:
            formfinding.export(out, "ply", os.path.join(out, "shell.ply"))
    # Linearity: under a uniform load and H "auto", heights scale with the load.
    loads = {n: formfinding.solve(project, overrides=merge(COMMON, o))["heights"] for n, o in CASES[:2]}
    ratio = loads["uniform-1"].max() / loads["uniform-0.5"].max()
    print(f"max height ratio uniform 1 / uniform 0.5: {ratio:.12f} (linear: 2)")
    if abs(ratio - 2) > 1e-9:
        failures.append(f"heights do not scale with a uniform load: ratio {ratio}")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print(f"all {len(CASES)} cases in equilibrium to {TOLERANCE:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
