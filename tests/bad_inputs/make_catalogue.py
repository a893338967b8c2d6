#!/usr/bin/env python3
"""Writes the input files of the bad-input catalogue (tests/bad_inputs/<case>/...).

The files are committed; this script documents how each was made and regenerates them
(deterministic). cases.json (hand-written) says how each case is run and what it must say.
Run: python3 tests/bad_inputs/make_catalogue.py
"""
import json
import math
import os
import random
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def disk(n_ring=12, rings=3, r=1.0, z=0.0):
    """A small planar disk: a centre vertex and `rings` rings of n_ring*k vertices (ccw faces)."""
    V = [(0.0, 0.0, z)]
    ring_start = [0]
    for k in range(1, rings + 1):
        ring_start.append(len(V))
        m = n_ring * k
        for i in range(m):
            a = 2 * math.pi * i / m
            V.append((r * k / rings * math.cos(a), r * k / rings * math.sin(a), z))
    F = []
    # centre fan
    for i in range(n_ring):
        F.append((0, 1 + i, 1 + (i + 1) % n_ring))
    for k in range(1, rings):
        a0, m0 = ring_start[k], n_ring * k
        a1, m1 = ring_start[k + 1], n_ring * (k + 1)
        i = j = 0
        while i < m0 or j < m1:
            # advance along the ring whose next vertex has the smaller angle
            ta = (i + 1) / m0 if i < m0 else 2
            tb = (j + 1) / m1 if j < m1 else 2
            if tb <= ta:
                F.append((a0 + i % m0, a1 + j, a1 + (j + 1) % m1))
                j += 1
            else:
                F.append((a0 + i, a1 + j % m1, a0 + (i + 1) % m0))
                i += 1
    return V, F


def write_obj(path, V, F, comment=None):
    with open(path, "w") as f:
        if comment:
            f.write("# %s\n" % comment)
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % v)
        for t in F:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def case(name):
    d = os.path.join(HERE, name)
    os.makedirs(d, exist_ok=True)
    return d


def project(d, **keys):
    p = {"plan": "plan.obj", "supports": "boundary", "loads": {"uniform": 1.0}, "method": "newton"}
    p.update(keys)
    with open(os.path.join(d, "project.json"), "w") as f:
        json.dump(p, f, indent=1)
        f.write("\n")


def png_chunk(tag, data):
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff)


def main():
    rnd = random.Random(8)
    V, F = disk()

    d = case("good")  # the valid project that pre-populates output folders ("an earlier result")
    write_obj(os.path.join(d, "plan.obj"), V, F, "small disk plan, %d vertices" % len(V))
    project(d)
    with open(os.path.join(d, "outline.json"), "w") as f:
        json.dump({"outer": [[math.cos(2 * math.pi * k / 12), math.sin(2 * math.pi * k / 12)] for k in range(12)]}, f)

    d = case("empty_file")
    open(os.path.join(d, "plan.obj"), "w").close()
    open(os.path.join(d, "empty.json"), "w").close()
    project(d)

    d = case("binary_garbage")
    data = bytes(rnd.getrandbits(8) for _ in range(4096))
    for fn in ("plan.obj", "plan.ply", "plan.stl", "plan.off", "garbage.json", "outline.json"):
        with open(os.path.join(d, fn), "wb") as f:
            f.write(data)
    project(d)

    d = case("non_manifold_edge")  # a third triangle on the edge (0, 1) of the centre fan
    V2 = V + [(0.3, 0.05, 0.0)]
    F2 = F + [(0, 1, len(V))]
    write_obj(os.path.join(d, "plan.obj"), V2, F2, "edge 0-1 in three faces")
    project(d)

    d = case("duplicate_faces")
    write_obj(os.path.join(d, "plan.obj"), V, F + [F[5]], "face 5 given twice")
    project(d)

    d = case("zero_area_triangle")  # a vertex exactly on the midpoint of an edge, used as a triangle
    V2 = V + [(0.5 * (V[1][0] + V[2][0]), 0.5 * (V[1][1] + V[2][1]), 0.0)]
    F2 = list(F) + [(1, len(V), 2)]
    write_obj(os.path.join(d, "plan.obj"), V2, F2, "face (1, mid, 2) has zero area")
    project(d)

    d = case("needle_degenerate")  # a needle whose apex angle underflows: 1e-17 relative height
    V2 = [(0, 0, 0), (1, 0, 0), (0.5, 1e-17, 0)]
    write_obj(os.path.join(d, "plan.obj"), V2, [(0, 1, 2)], "a triangle of height 1e-17")
    project(d)

    d = case("flipped_orientation")  # one face of the disk given clockwise
    F2 = list(F)
    F2[7] = (F[7][0], F[7][2], F[7][1])
    write_obj(os.path.join(d, "plan.obj"), V, F2, "face 7 clockwise, the rest ccw")
    project(d)

    d = case("disconnected_pieces")  # two disks side by side
    Vb = [(x + 3.0, y, z) for (x, y, z) in V]
    Fb = [(a + len(V), b + len(V), c + len(V)) for (a, b, c) in F]
    write_obj(os.path.join(d, "plan.obj"), V + Vb, F + Fb, "two disjoint disks")
    project(d)

    d = case("disconnected_unsupported_piece")  # two disks, supports on the first disk's rim only
    write_obj(os.path.join(d, "plan.obj"), V + Vb, F + Fb, "two disjoint disks")
    project(d, supports={"vertices": list(range(1 + 12 + 24, len(V)))})

    d = case("non_planar_plan")
    V2 = [(x, y, 0.1 * (1 - x * x - y * y)) for (x, y, z) in V]
    write_obj(os.path.join(d, "plan.obj"), V2, F, "a bulged plan")
    project(d)

    d = case("nan_load")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    with open(os.path.join(d, "loads.csv"), "w") as f:
        f.write("id,load\n")
        for i in range(len(V)):
            f.write("%d,%s\n" % (i, "nan" if i == 3 else "1"))
    project(d, loads={"csv": "loads.csv"})

    d = case("negative_load")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, loads={"uniform": -1.0})

    d = case("enormous_load")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, loads={"uniform": 1e308})

    d = case("load_map_not_image")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    with open(os.path.join(d, "map.png"), "w") as f:
        f.write("this is a text file, not a PNG image\n")
    project(d, loads={"image": "map.png", "min": 0.5, "max": 2.0})

    d = case("load_map_truncated_png")  # a valid PNG signature and IHDR, then the data cut off
    write_obj(os.path.join(d, "plan.obj"), V, F)
    ihdr = struct.pack(">IIBBBBB", 64, 64, 8, 0, 0, 0, 0)
    raw = b"".join(b"\0" + bytes([x * 4 for x in range(64)]) for _ in range(64))
    png = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", zlib.compress(raw))
    with open(os.path.join(d, "map.png"), "wb") as f:
        f.write(png[: len(png) // 2])
    project(d, loads={"image": "map.png", "min": 0.5, "max": 2.0})

    d = case("h_infeasible")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, H=0.05)

    d = case("no_supports")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, supports={"vertices": []})

    d = case("every_vertex_support")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, supports={"vertices": list(range(len(V)))})

    d = case("self_intersecting_outline")  # a bow tie
    with open(os.path.join(d, "outline.json"), "w") as f:
        json.dump({"outer": [[0, 0], [2, 0], [0, 1], [2, 1]]}, f)
    with open(os.path.join(d, "project.json"), "w") as f:
        json.dump({"plan": {"outline": "outline.json", "max_edge": 0.3}}, f)
        f.write("\n")

    # DXF outlines that Debian's dxflib 3.26 cannot read safely (found by the outline fuzzer): an
    # LWPOLYLINE vertex count it would overflow on, once plainly and once hidden behind a line longer
    # than dxflib's 1023-byte line pieces (the text reader pairs the lines differently), and garbage.
    d = case("malformed_dxf")
    head = "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n"
    tail = "70\n1\n10\n0\n20\n0\n10\n1\n20\n0\n10\n0\n20\n1\n0\nENDSEC\n0\nEOF\n"
    with open(os.path.join(d, "huge_count.dxf"), "w") as f:
        f.write(head + "8\n0\n90\n4999999999999998\n" + tail)
    with open(os.path.join(d, "count_behind_long_line.dxf"), "w") as f:
        f.write(head + "8\n" + "A" * 1023 + "90\n1234567890\n" + tail)
    with open(os.path.join(d, "garbage.dxf"), "wb") as f:
        f.write(data)

    # Numbers out of every integer type's range where a mesh file holds a count or an index (found by
    # the mesh fuzzer: a PLY face index beyond 2^63 was cast to long long for its message, undefined
    # behaviour). The readers compare them as doubles and print them as the doubles they are.
    d = case("huge_numbers")
    ply_head = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                "element face 1\n")
    verts = "0 0 0\n1 0 0\n0 1 0\n"
    index_list = "property list uchar int vertex_indices\nend_header\n"
    with open(os.path.join(d, "huge_index.ply"), "w") as f:
        f.write(ply_head + index_list + verts + "3 0 1 7" + "3" * 80 + "\n")
    with open(os.path.join(d, "huge_negative_index.ply"), "w") as f:
        f.write(ply_head + index_list + verts + "3 0 1 -1e300\n")
    with open(os.path.join(d, "huge_face_size.ply"), "w") as f:
        f.write(ply_head + index_list + verts + "1e300 0 1 2\n")
    with open(os.path.join(d, "infinite_face_size.ply"), "w") as f:
        f.write(ply_head + index_list + verts + "inf 0 1 2\n")
    with open(os.path.join(d, "huge_list_length.ply"), "w") as f:
        f.write(ply_head + "property list int int other\n" + index_list + verts + "1e300 5 3 0 1 2\n")
    with open(os.path.join(d, "most_negative_index.obj"), "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -9223372036854775808 2 3\n")

    d = case("unknown_key")
    write_obj(os.path.join(d, "plan.obj"), V, F)
    project(d, loads={"unifrom": 1.0})

    d = case("medium")  # its shell.obj fits into the tmpfs next to the earlier result, its CSVs do not
    Vm, Fm = disk(n_ring=12, rings=5)
    write_obj(os.path.join(d, "plan.obj"), Vm, Fm, "disk, %d vertices" % len(Vm))
    project(d)

    d = case("big")  # a plan whose result does not fit into the 64 KiB tmpfs (full-disk case)
    Vb, Fb = disk(n_ring=12, rings=30)
    write_obj(os.path.join(d, "plan.obj"), Vb, Fb, "disk, %d vertices" % len(Vb))
    project(d)

    # A small shell (twice the load of good/, so every file differs) with an export list: its result
    # and export.obj fit into the 64 KiB tmpfs beside the earlier result, its STEP export does not;
    # missing_folder.json exports into a folder that does not exist. Either way the solve must
    # leave the earlier result as it was (the exports are part of the result's all-or-nothing set).
    d = case("solve_export")
    Vs, Fs = disk(n_ring=6, rings=2)
    write_obj(os.path.join(d, "plan.obj"), Vs, Fs, "disk, %d vertices" % len(Vs))
    project(d, loads={"uniform": 2.0},
            export=[{"format": "obj", "file": "export.obj"}, {"format": "step", "file": "shell.step"}])
    with open(os.path.join(d, "missing_folder.json"), "w") as f:
        json.dump({"plan": "plan.obj", "supports": "boundary", "loads": {"uniform": 2.0}, "method": "newton",
                   "export": [{"format": "csv", "file": "net.csv"},
                              {"format": "dxf", "file": "no_such_folder/shell.dxf"}]}, f, indent=1)
        f.write("\n")

    # Free edges (issue 14): a 10 m square outline (and a 5 x 5 grid of it, an octagon) with one
    # project per refusal: sag outside (0, 0.5) or not a number, a sag that folds a triangle of a
    # mesh plan, a support on a hole the outline lacks, a straight free edge, an outward one under
    # ipopt, no support at all.
    d = case("free_edges")
    with open(os.path.join(d, "outline.json"), "w") as f:
        json.dump({"outer": [[0, 0], [10, 0], [10, 10], [0, 10]]}, f)
        f.write("\n")
    with open(os.path.join(d, "octagon.json"), "w") as f:
        json.dump({"outer": [[round(5 + 5 * math.cos(math.pi * k / 4), 12), round(5 + 5 * math.sin(math.pi * k / 4), 12)]
                             for k in range(8)]}, f)
        f.write("\n")
    n, h = 5, 2.5
    Vg = [(x * h, y * h, 0.0) for y in range(n) for x in range(n)]
    Fg = []
    for y in range(n - 1):
        for x in range(n - 1):
            a = y * n + x
            Fg += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)] if (x + y) % 2 == 0 else [(a, a + 1, a + n), (a + 1, a + n + 1, a + n)]
    write_obj(os.path.join(d, "grid.obj"), Vg, Fg, "10 m square, 5 x 5 grid")
    outline = {"outline": "outline.json", "max_edge": 2}
    corners = {"corners": True}
    for name, keys in [
            ("sag_zero", {"plan": outline, "supports": corners, "free_edges": {"sag": 0}}),
            ("sag_half", {"plan": outline, "supports": corners, "free_edges": {"sag": 0.5}}),
            ("sag_string", {"plan": outline, "supports": corners, "free_edges": {"sag": "0.1"}}),
            ("sag_folds", {"plan": "grid.obj", "supports": corners, "free_edges": {"sag": 0.3}}),
            ("missing_hole", {"plan": outline, "supports": {"holes": [0]}}),
            ("straight", {"plan": outline, "supports": corners}),
            ("outward_ipopt", {"plan": {"outline": "octagon.json", "max_edge": 2},
                               "supports": {"boundary": False, "points": [[10, 5], [0, 5]]}, "method": "ipopt"}),
            ("no_support", {"plan": outline, "supports": {"boundary": False}})]:
        p = {"loads": {"uniform": 1.0}, "method": "newton"}
        p.update(keys)
        with open(os.path.join(d, name + ".json"), "w") as f:
            json.dump(p, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
