#!/usr/bin/env python3
"""Writes load_map.png (128 x 128, 8-bit grey): the load intensity over the plan's bounding box,
white = loads.max, black = loads.min, top row = largest y. A Fig. 4 style distribution: a heavy
patch towards the top left, a lighter one bottom right and a band of load along the diagonal."""
import math
import struct
import zlib

W = H = 128


def grey(col, row):
    x, y = (col + 0.5) / W, 1.0 - (row + 0.5) / H  # plan coordinates in [0, 1], y up
    g = 0.15
    g += 0.85 * math.exp(-((x - 0.3) ** 2 + (y - 0.72) ** 2) / (2 * 0.09 ** 2))
    g += 0.5 * math.exp(-((x - 0.72) ** 2 + (y - 0.28) ** 2) / (2 * 0.12 ** 2))
    g += 0.25 * math.exp(-((x - y) ** 2) / (2 * 0.05 ** 2))
    return min(1.0, g)


def png(width, height, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    import os
    rows = [[round(255 * grey(c, r)) for c in range(W)] for r in range(H)]
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "load_map.png")
    with open(out, "wb") as f:
        f.write(png(W, H, rows))
    print("wrote", out)
