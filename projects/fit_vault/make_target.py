#!/usr/bin/env python3
"""Writes target.obj: a designer's surface to fit, a cloister-like dome over the 10 x 10 m square of
projects/fit_vault, z = 3 (1 - |p - c|^2 / 50) (c = (5, 5): 3 m at the centre, 0 at the four
corners, 1.5 m at the middle of each side), on a square grid of its own (40 x 40 cells from -0.25
to 10.25, so it covers the plan and its arched edges and shares none of the plan's vertices)."""
import os

CELLS, LO, HI, RISE = 40, -0.25, 10.25, 3.0


def height(x, y):
    return RISE * (1.0 - ((x - 5.0) ** 2 + (y - 5.0) ** 2) / 50.0)


def main():
    lines = ["# dome target for projects/fit_vault (make_target.py)"]
    step = (HI - LO) / CELLS
    for j in range(CELLS + 1):
        for i in range(CELLS + 1):
            x, y = LO + i * step, LO + j * step
            lines.append("v %.12g %.12g %.12g" % (x, y, height(x, y)))
    index = lambda i, j: 1 + j * (CELLS + 1) + i  # 1-based OBJ index
    for j in range(CELLS):
        for i in range(CELLS):
            a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            lines.append("f %d %d %d" % (a, b, c))
            lines.append("f %d %d %d" % (a, c, d))
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "target.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
