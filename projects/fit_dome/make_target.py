#!/usr/bin/env python3
"""Writes target.obj: a designer's surface to fit, a pointed dome of rise 3.5 over the dome's
96-gon of radius 5, z = 3.5 (1 - (r/5)^2)^0.6 (0 beyond r = 5), on a polar grid of its own
(24 rings of 64 vertices out to r = 5 and one more at r = 5.1, so it covers the plan, is 0 on
the plan's rim and shares none of the plan's vertices)."""
import math
import os

RINGS, SEGMENTS, RISE = 25, 64, 3.5


def height(r):
    return RISE * max(0.0, 1.0 - (r / 5.0) ** 2) ** 0.6


def main():
    lines = ["# pointed dome target for projects/fit_dome (make_target.py)", "v 0 0 %.12g" % height(0.0)]
    for k in range(1, RINGS + 1):
        r = 5.0 * k / (RINGS - 1) if k < RINGS else 5.1
        for s in range(SEGMENTS):
            a = 2 * math.pi * (s + 0.5 * (k % 2)) / SEGMENTS
            lines.append("v %.12g %.12g %.12g" % (r * math.cos(a), r * math.sin(a), height(r)))
    ring = lambda k, s: 2 + (k - 1) * SEGMENTS + (s % SEGMENTS)  # 1-based OBJ index
    for s in range(SEGMENTS):
        lines.append("f 1 %d %d" % (ring(1, s), ring(1, s + 1)))
    for k in range(1, RINGS):
        shift = k % 2  # odd rings are rotated by half a segment
        for s in range(SEGMENTS):
            a, b = ring(k, s), ring(k, s + 1)
            c, d = ring(k + 1, s + shift), ring(k + 1, s + 1 + shift)
            lines.append("f %d %d %d" % (a, c, d) if shift == 0 else "f %d %d %d" % (a, c, b))
            lines.append("f %d %d %d" % (a, d, b) if shift == 0 else "f %d %d %d" % (b, c, d))
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "target.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
