#!/usr/bin/env python3
"""Writes the seed inputs of the corpora fuzz/corpus/<target>/ from projects/ and the bad-input catalogue.

Deterministic; the output is committed. Run: python3 fuzz/make_corpus.py
mesh_fuzzer and outline_fuzzer inputs start with one selector byte (see their sources).
"""
import glob
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
CAT = os.path.join(SRC, "tests", "bad_inputs")


def out_dir(target):
    # The folder also holds the inputs that scripts/fuzz-explore.sh merged in (named by their SHA-1):
    # only the seeds' own files are rewritten, nothing is removed.
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    return d


def put(d, name, data):
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def small(paths, limit=65536):
    return [p for p in paths if os.path.getsize(p) <= limit]


def read_obj(path):
    V, F = [], []
    for line in open(path):
        t = line.split()
        if t and t[0] == "v":
            V.append(tuple(float(x) for x in t[1:4]))
        elif t and t[0] == "f":
            F.append(tuple(int(x.split("/")[0]) - 1 for x in t[1:4]))
    return V, F


def png(width, height, color_type, bit_depth, pixel):
    channels = {0: 1, 2: 3, 4: 2, 6: 4, 3: 1}[color_type]
    rows = []
    for y in range(height):
        row = bytearray([0])
        for x in range(width):
            for c in range(channels):
                v = pixel(x, y, c)
                row += struct.pack(">H", v) if bit_depth == 16 else bytes([v & 0xFF])
        rows.append(bytes(row))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    body = chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0))
    if color_type == 3:
        body += chunk(b"PLTE", bytes(range(0, 256, 16)) * 3)
    body += chunk(b"IDAT", zlib.compress(b"".join(rows)))
    return b"\x89PNG\r\n\x1a\n" + body + chunk(b"IEND", b"")


def main():
    d = out_dir("project_file_fuzzer")
    for p in sorted(glob.glob(os.path.join(SRC, "projects", "*", "project.json")) +
                    glob.glob(os.path.join(SRC, "projects", "study", "*.json")) +
                    glob.glob(os.path.join(CAT, "*", "project.json"))):
        put(d, os.path.basename(os.path.dirname(p)) + "_" + os.path.basename(p), read(p))
    # The free-edge keys (issue 14): the catalogue's refusals, and the support forms side by side.
    for p in sorted(glob.glob(os.path.join(CAT, "free_edges", "*.json"))):
        if os.path.basename(p) not in ("outline.json", "octagon.json"):
            put(d, "free_edges_" + os.path.basename(p), read(p))
    put(d, "free_edges_support_forms.json",
        b'{"plan": {"outline": "outline.json", "max_edge": 1}, "supports": {"boundary": "outer", '
        b'"corners": true, "segments": [0, 2], "holes": [0], "points": [[5, 0], [2, 2, 0.5]], '
        b'"vertices": [3], "heights": {"3": 0.25}}, "free_edges": {"sag": 0.12}, "method": "flips"}\n')
    put(d, "free_edges_mesh_plan.json",
        b'{"plan": "plan.obj", "supports": {"corners": true}, "free_edges": {"sag": 1e-300}, "rise": 2}\n')

    d = out_dir("outline_fuzzer")
    for p in sorted(glob.glob(os.path.join(SRC, "projects", "*", "outline.json")) +
                    glob.glob(os.path.join(CAT, "*", "outline.json"))):
        put(d, os.path.basename(os.path.dirname(p)) + ".json", b"\0" + read(p))
    square = ("0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n4\n70\n1\n"
              "10\n0\n20\n0\n10\n4\n20\n0\n42\n0.5\n10\n4\n20\n3\n10\n0\n20\n3\n"
              "0\nCIRCLE\n8\n0\n10\n2\n20\n1.5\n40\n0.5\n0\nENDSEC\n0\nEOF\n")
    put(d, "square_hole.dxf", b"\1" + square.encode())

    d = out_dir("csv_fuzzer")
    for p in sorted(small(glob.glob(os.path.join(CAT, "*.csv")) + glob.glob(os.path.join(CAT, "*", "*.csv")))):
        put(d, os.path.basename(p), read(p))
    put(d, "quoted.csv", b'id,"load",note\r\n0,1.5,"a, b"\r\n1,2e-3,x\r\n3,7,\r\n')

    d = out_dir("load_map_fuzzer")
    put(d, "loadmap.png", read(os.path.join(SRC, "projects", "loadmap", "load_map.png")))
    put(d, "grey8.png", png(7, 5, 0, 8, lambda x, y, c: 30 * x + y))
    put(d, "grey16.png", png(4, 3, 0, 16, lambda x, y, c: 5000 * x + 97 * y))
    put(d, "rgb8.png", png(5, 4, 2, 8, lambda x, y, c: (40 * x + 60 * c + y) % 256))
    put(d, "rgba8.png", png(3, 3, 6, 8, lambda x, y, c: (70 * x + 30 * c) % 256))
    put(d, "grey_alpha8.png", png(3, 2, 4, 8, lambda x, y, c: 100 * c + x))
    put(d, "palette.png", png(4, 4, 3, 8, lambda x, y, c: (x + 4 * y) % 16))
    put(d, "grey1.png", png(8, 2, 0, 1, lambda x, y, c: 0xAA if x == 0 else 0))

    d = out_dir("mesh_fuzzer")
    V, F = read_obj(os.path.join(CAT, "good", "plan.obj"))
    V, F = V[:19], [f for f in F if max(f) < 19]  # the centre of the disk: small seeds
    obj = "".join("v %r %r %r\n" % v for v in V) + "".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in F)
    put(d, "disk.obj", b"\0" + obj.encode())
    put(d, "disk_slashes.obj", b"\0" + ("".join("v %r %r %r\nvn 0 0 1\n" % v for v in V) +
                                        "".join("f %d//1 %d//1 -1\n" % (a + 1, b + 1) for a, b, c in F[:1])).encode())
    off = "OFF\n%d %d 0\n" % (len(V), len(F)) + "".join("%r %r %r\n" % v for v in V) + \
          "".join("3 %d %d %d\n" % f for f in F)
    put(d, "disk.off", b"\1" + off.encode())
    head = "ply\nformat %s 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\n" \
           "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
    ply_ascii = (head % ("ascii", len(V), len(F))) + "".join("%r %r %r\n" % v for v in V) + \
                "".join("3 %d %d %d\n" % f for f in F)
    put(d, "disk_ascii.ply", b"\2" + ply_ascii.encode())
    ply_bin = (head % ("binary_little_endian", len(V), len(F))).encode() + \
              b"".join(struct.pack("<ddd", *v) for v in V) + b"".join(struct.pack("<Biii", 3, *f) for f in F)
    put(d, "disk_binary.ply", b"\2" + ply_bin)
    stl = bytearray(80) + struct.pack("<I", len(F))
    for f in F:
        stl += struct.pack("<fff", 0, 0, 1) + b"".join(struct.pack("<fff", *V[i]) for i in f) + b"\0\0"
    put(d, "disk_binary.stl", b"\3" + bytes(stl))
    stl_ascii = "solid disk\n" + "".join(
        "facet normal 0 0 1\nouter loop\n" + "".join("vertex %r %r %r\n" % V[i] for i in f) + "endloop\nendfacet\n"
        for f in F[:4]) + "endsolid disk\n"
    put(d, "disk_ascii.stl", b"\3" + stl_ascii.encode())
    for name, sel in (("non_manifold_edge", 0), ("duplicate_faces", 0), ("flipped_orientation", 0),
                      ("zero_area_triangle", 0), ("needle_degenerate", 0)):
        put(d, name + ".obj", bytes([sel]) + read(os.path.join(CAT, name, "plan.obj")))


if __name__ == "__main__":
    main()
