"""Equilibrium of a result folder recomputed from its files alone (vertices.csv, edges.csv): for the
CLI tests. residual(d) -> (worst, V, E): worst = max over free vertices of
|sum_j q_ij (X_i - X_j) - (0, 0, load_i)| (exact sums, math.fsum) / the largest load; V and E the
rows of vertices.csv and edges.csv (dicts of strings)."""
import csv
import math


def residual(d):
    V = list(csv.DictReader(open(d + "/vertices.csv")))
    E = list(csv.DictReader(open(d + "/edges.csv")))
    X = [(float(v["x"]), float(v["y"]), float(v["z"])) for v in V]
    net = [[[], [], []] for _ in V]
    for e in E:
        i, j, q = int(e["i"]), int(e["j"]), float(e["force_density"])
        for a, b in ((i, j), (j, i)):
            for k in range(3):
                net[a][k].append(q * (X[a][k] - X[b][k]))
    loads = [float(v["load"]) for v in V]
    worst = 0
    for v, row in enumerate(V):
        if row["support"] == "1":
            continue
        f = [math.fsum(net[v][k]) for k in range(3)]
        worst = max(worst, math.hypot(f[0], f[1], f[2] - loads[v]))
    return worst / max(loads), V, E
