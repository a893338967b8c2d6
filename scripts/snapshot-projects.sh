#!/usr/bin/env bash
# Runs every bundled project through every command a user runs on it and writes a manifest of the
# result files with time stamps and timings removed, so that two builds can be compared:
#   bash scripts/snapshot-projects.sh build/bin/formfind OUT_DIR      -> OUT_DIR/manifest.txt
#   diff before/manifest.txt after/manifest.txt                       (empty: byte-identical results)
# What is normalised (and only that): report.json / summary.json keys that hold seconds or dates,
# the seconds columns of summary.csv, STEP's FILE_NAME time stamp, IGES's date fields.
set -euo pipefail
FF=$(realpath "$1")
OUT=$2
SRC=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$OUT"
mkdir -p "$OUT"
cd "$OUT"
run() { "$FF" "$@" > /dev/null 2>&1 || echo "exit $? : formfind $*" >> exits.txt; }
for p in dome loadmap courtyard pillars outline; do
  run solve "$SRC/projects/$p/project.json" -o "$p" -q
  for fmt in step iges dxf obj ply stl csv; do run export "$p" --format $fmt -o "$p/export.$fmt"; done
  run export "$p" --format step --thickness 0.1 -o "$p/solid.step"
  run export "$p" --format dxf --members -o "$p/members.dxf"
done
for m in newton ipopt flips; do run solve "$SRC/projects/dome/project.json" --method $m -o "dome-$m" -q; done
run pack dome/shell.obj -o dome-packed
run export dome-packed --format step --spheres -o dome-packed/spheres.step
run pack --project "$SRC/projects/packed_dome/project.json" -o packed_dome
run mesh-plan "$SRC/projects/outline/outline.json" --max-edge 0.4 -o outline-plan.obj
run operators "$SRC/projects/dome/plan.obj" -o operators
# Capacity targets: the dome plan's circumcentric dual areas (w = 0), every other one 5% larger
# (the areas still sum to the plan area: the larger cells alternate with the rest scaled down).
python3 - operators/vertices.csv > targets.csv <<'PY'
import sys
rows = [l.strip().split(",") for l in open(sys.argv[1])][1:]
a = [float(r[2]) for r in rows]
up = [x * (1.05 if i % 2 else 1.0) for i, x in enumerate(a)]
k = sum(a) / sum(up)
print("id,target_dual_area")
for i, x in enumerate(up):
    print("%d,%.17g" % (i, x * k))
PY
run capacity "$SRC/projects/dome/plan.obj" --targets targets.csv -o capacity
run wellcenter "$SRC/projects/dome/plan.obj" -o wellcenter
run study "$SRC/projects/study/study.json" -o study --jobs 2
touch exits.txt
python3 - <<'PY'
import hashlib, json, os, re
def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items()
                if not re.search(r"seconds|time|date|elapsed|_s$|wall|cpu", k)}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o
lines = []
for root, dirs, files in os.walk("."):
    dirs.sort()
    for f in sorted(files):
        path = os.path.join(root, f)[2:]
        if path == "manifest.txt":
            continue
        data = open(path, "rb").read()
        if f.endswith(".json"):
            try:
                data = json.dumps(strip(json.loads(data)), sort_keys=True).encode()
            except ValueError:
                pass
        elif f.endswith((".step", ".stp")):
            data = re.sub(rb"FILE_NAME\(.*?\);", b"FILE_NAME();", data, flags=re.S)
        elif f.endswith((".iges", ".igs")):
            data = re.sub(rb"\d{8}\.\d{6}", b"DATE", data)
        elif f == "summary.csv":
            rows = data.decode().splitlines()
            head = rows[0].split(",") if rows else []
            keep = [i for i, h in enumerate(head) if not re.search(r"seconds|time", h)]
            data = "\n".join(",".join(r.split(",")[i] for i in keep if i < len(r.split(","))) for r in rows).encode()
        lines.append("%s  %s" % (hashlib.sha256(data).hexdigest(), path))
open("manifest.txt", "w").write("\n".join(lines) + "\n")
print("%d files; manifest.txt" % len(lines))
PY
