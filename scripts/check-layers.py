#!/usr/bin/env python3
"""Checks that the include arrows point one way (docs/ARCHITECTURE.md).

Each folder of formfinding/ may include its own folder and the layers below it (BELOW); solver/
includes nothing of formfinding/ or gui/; nothing outside gui/ includes Qt. Prints every include
that breaks a rule and exits 1, else prints a summary and exits 0.
Usage: python3 scripts/check-layers.py [SOURCE_DIR]
"""
import os
import re
import sys

BELOW = {
    "base": [],
    "mesh": ["base"],
    "plan": ["mesh", "base"],
    "weights": ["mesh", "base"],
    "packing": ["mesh", "base"],
    "shell": ["weights", "packing", "mesh", "base"],
    "io": ["shell", "weights", "packing", "plan", "mesh", "base"],
    "export": ["io", "shell", "weights", "packing", "plan", "mesh", "base"],
    "study": ["export", "io", "shell", "weights", "packing", "plan", "mesh", "base"],
}
INCLUDE = re.compile(r'\s*#\s*include\s*[<"]([^>"]+)[>"]')


def sources(folder):
    for root, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith((".h", ".cpp")):
                yield os.path.join(root, f)


def includes(path):
    for n, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
        m = INCLUDE.match(line)
        if m:
            yield n, m.group(1)


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    os.chdir(src)
    problems = []
    folders = sorted(d for d in os.listdir("formfinding") if os.path.isdir(os.path.join("formfinding", d)))
    for d in folders:
        if d != "cli" and d not in BELOW:
            problems.append("formfinding/%s/ is not a known layer (add it to BELOW and docs/ARCHITECTURE.md)" % d)
    loose = [f for f in os.listdir("formfinding") if f.endswith((".h", ".cpp"))]
    problems += ["formfinding/%s is in no layer folder" % f for f in loose]
    checked = 0
    for layer, below in BELOW.items():
        for path in sources(os.path.join("formfinding", layer)):
            checked += 1
            for n, inc in includes(path):
                m = re.match(r"formfinding/([a-z_]+)/", inc)
                if m and m.group(1) != layer and m.group(1) not in below:
                    problems.append("%s:%d: %s is above %s" % (path, n, inc, layer))
                if inc.startswith("gui/") or inc.startswith("Q"):
                    problems.append("%s:%d: %s (no Qt or GUI below gui/)" % (path, n, inc))
    for top in ("solver", "formfinding/cli", "python"):
        for path in sources(top):
            checked += 1
            for n, inc in includes(path):
                if top == "solver" and inc.startswith(("formfinding/", "gui/")):
                    problems.append("%s:%d: %s (solver/ is below the domain)" % (path, n, inc))
                if inc.startswith("gui/") or re.match(r"Q[A-Z]|Qt", inc):
                    problems.append("%s:%d: %s (no Qt or GUI below gui/)" % (path, n, inc))
    for p in problems:
        print(p)
    if problems:
        return 1
    print("layers: %d files, every include points down" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
