#!/usr/bin/env python3
"""Checks that no function is longer than LIMIT lines (docs/ARCHITECTURE.md, STYLE.md 13).

Reads the C++ sources of formfinding/, solver/, gui/ and python/ with universal-ctags, which gives
each function's first and last line; a function's length counts both, so lambdas and comments inside
it count too. Prints every function over the limit, longest first, and exits 1; else prints the
longest function and exits 0. Exits 2 when ctags is missing or fails.
Usage: python3 scripts/check-function-length.py [SOURCE_DIR] [--limit N]
"""
import json
import os
import shutil
import subprocess
import sys

FOLDERS = ("formfinding", "solver", "gui", "python")
LIMIT = 120


def sources(folder):
    for root, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith((".h", ".cpp")):
                yield os.path.join(root, f)


def functions(ctags, paths):
    """Yields (length, path, line, name) for every function definition ctags finds in paths; length
    is None where ctags found no end line."""
    out = subprocess.run([ctags, "--languages=C++", "--kinds-C++=f", "--fields=+ne", "-o", "-",
                          "--output-format=json"] + paths,
                         check=True, capture_output=True, text=True).stdout
    for row in out.splitlines():
        tag = json.loads(row)
        if tag.get("_type") != "tag" or tag.get("kind") != "function":
            continue
        name = "lambda" if tag["name"].startswith("__anon") else tag["name"]
        scope = tag.get("scope", "").split("::")[-1]
        if scope and not scope.startswith("__anon"):
            name = scope + "::" + name
        length = tag["end"] - tag["line"] + 1 if "end" in tag else None
        yield length, tag["path"], tag["line"], name


def main():
    args = sys.argv[1:]
    limit = LIMIT
    if "--limit" in args:
        i = args.index("--limit")
        limit = int(args[i + 1])
        del args[i:i + 2]
    src = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    os.chdir(src)
    ctags = shutil.which("ctags-universal") or shutil.which("universal-ctags") or shutil.which("ctags")
    if not ctags:
        print("function_length: universal-ctags is not installed")
        return 2
    paths = [p for folder in FOLDERS if os.path.isdir(folder) for p in sources(folder)]
    try:
        found = list(functions(ctags, paths))
    except (subprocess.CalledProcessError, ValueError) as e:
        print("function_length: ctags failed: %s" % e)
        return 2
    unknown = [f for f in found if f[0] is None]
    for _, path, line, name in unknown:
        print("%s:%d: %s has no end line (ctags could not parse it)" % (path, line, name))
    found = sorted((f for f in found if f[0] is not None), reverse=True)
    long = [f for f in found if f[0] > limit]
    for length, path, line, name in long:
        print("%s:%d: %s is %d lines (limit %d)" % (path, line, name, length, limit))
    if long or unknown:
        return 1
    if found:
        length, path, line, name = found[0]
        print("function_length: %d functions in %d files, none over %d lines (longest: %s, %s:%d, %d lines)"
              % (len(found), len(paths), limit, name, path, line, length))
    return 0


if __name__ == "__main__":
    sys.exit(main())
