#!/usr/bin/env bash
# Runs the bad-input catalogue tests/bad_inputs/cases.json against formfind (issue 8).
# For every case: the exit code is the expected non-zero one (never a signal), stderr has at most
# three lines and contains the expected words, the output folder (pre-populated with an earlier
# good result) is bit-for-bit untouched and holds no partial or temporary file. Cases whose
# "output" is "not_converged" instead check that the best iterate was written, marked
# "converged": false, with no temporary file left. Cases needing mount (read-only bind, a
# 64 KiB tmpfs) are skipped with a message where mounting is not permitted.
# Usage: bash bad_inputs_cli.sh /path/to/formfind /path/to/source
set -euo pipefail
FORMFIND=$(realpath "$1")
SRC=$(realpath "$2")
export FORMFIND SRC
exec python3 - <<'PY'
import hashlib, json, os, shutil, subprocess, sys, tempfile

formfind = os.environ["FORMFIND"]
src = os.environ["SRC"]
cat_dir = os.path.join(src, "tests", "bad_inputs")
cases = json.load(open(os.path.join(cat_dir, "cases.json")))["cases"]
work = tempfile.mkdtemp(prefix="ff_bad_inputs_")
mounts = []
failures = []
skipped = []


def run(args, timeout=300):
    try:
        p = subprocess.run([formfind] + args, capture_output=True, text=True, errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return p


def snapshot(path):
    """{relative path: sha256} of every file under path (or of the file itself)."""
    if os.path.isfile(path):
        return {".": hashlib.sha256(open(path, "rb").read()).hexdigest()}
    out = {}
    for root, dirs, files in os.walk(path):
        for f in files:
            full = os.path.join(root, f)
            out[os.path.relpath(full, path)] = hashlib.sha256(open(full, "rb").read()).hexdigest()
        for d in dirs:
            out[os.path.relpath(os.path.join(root, d), path) + "/"] = "dir"
    return out


def try_mount(args):
    r = subprocess.run(["mount"] + args, capture_output=True, text=True)
    return r.returncode == 0, r.stderr.strip()


# The earlier good result every output folder starts with.
earlier = os.path.join(work, "earlier")
p = run(["solve", os.path.join(cat_dir, "good", "project.json"), "-o", earlier, "-q"])
if p is None or p.returncode != 0:
    print("the good project does not solve:", p and p.stderr)
    sys.exit(1)

try:
    for c in cases:
        name = c["name"]
        base = os.path.join(work, name)
        os.makedirs(base)
        out = os.path.join(base, "out")
        kind = c.get("output", "folder")
        if kind == "tmpfs":
            os.makedirs(out)
            ok, err = try_mount(["-t", "tmpfs", "-o", "size=" + c.get("tmpfs_size", "64k"), "tmpfs", out])
            if not ok:
                skipped.append("%s (cannot mount a tmpfs: %s)" % (name, err))
                continue
            mounts.append(out)
            for f in os.listdir(earlier):
                shutil.copy2(os.path.join(earlier, f), out)
        elif kind == "readonly":
            staging = os.path.join(base, "staging")
            shutil.copytree(earlier, os.path.join(staging, "out"))
            ro = os.path.join(base, "ro")
            os.makedirs(ro)
            ok, err = try_mount(["--bind", staging, ro])
            if ok:
                mounts.append(ro)
                ok, err = try_mount(["-o", "remount,ro,bind", ro])
            if not ok:
                skipped.append("%s (cannot make a read-only bind mount: %s)" % (name, err))
                continue
            out = os.path.join(ro, "out")
        elif kind == "file":
            with open(out, "w") as f:
                f.write("an earlier file where the output folder should be\n")
        elif kind in ("folder", "not_converged"):
            shutil.copytree(earlier, out)
        elif kind == "none":
            pass
        else:
            failures.append("%s: unknown output kind %s" % (name, kind))
            continue
        before_out = snapshot(out) if os.path.exists(out) else None
        before_base = sorted(os.listdir(base))
        args = [a.replace("{case}", cat_dir).replace("{out}", out).replace("{earlier}", earlier) for a in c["args"]]
        p = run(args, c.get("timeout", 300))
        problems = []
        if p is None:
            problems.append("timed out (hang?)")
        else:
            lines = [l for l in p.stderr.splitlines() if l.strip()]
            if p.returncode < 0 or p.returncode >= 128:
                problems.append("killed by a signal / crashed (exit %d)" % p.returncode)
            elif p.returncode == 0:
                problems.append("exit 0, expected a failure")
            elif p.returncode != c.get("exit", 1):
                problems.append("exit %d, expected %d" % (p.returncode, c.get("exit", 1)))
            if len(lines) > 3:
                problems.append("%d lines on stderr (at most 3)" % len(lines))
            if not lines:
                problems.append("nothing on stderr")
            for word in ([c["stderr"]] if isinstance(c["stderr"], str) else c["stderr"]):
                if word not in p.stderr:
                    problems.append("stderr lacks %r" % word)
            if kind == "not_converged":
                after = snapshot(out)
                temps = [f for f in after if ".tmp" in f]
                if temps:
                    problems.append("temporary files left: %s" % temps)
                try:
                    rep = json.load(open(os.path.join(out, c.get("report", "report.json"))))
                    if rep.get("converged") is not False:
                        problems.append("report.json does not say \"converged\": false")
                except Exception as e:
                    problems.append("no readable report.json with the best iterate (%s)" % e)
                for f in c.get("written", []):
                    if not os.path.isfile(os.path.join(out, f)) or after.get(f) == before_out.get(f):
                        problems.append("best iterate file %s not written" % f)
            elif before_out is not None:
                after = snapshot(out)
                if after != before_out:
                    changed = sorted(set(after.items()) ^ set(before_out.items()))
                    problems.append("output folder changed: %s" % [k for k, _ in changed][:6])
            if sorted(os.listdir(base)) != before_base:
                problems.append("stray files next to the output folder: %s" %
                                sorted(set(os.listdir(base)) - set(before_base)))
        status = "ok" if not problems else "FAIL"
        first = (p.stderr.strip().splitlines() or [""])[0] if p is not None else ""
        print("%-34s %s  exit %s  %s" % (name, status, p.returncode if p else "-", first[:150]))
        if problems:
            failures.append("%s: %s" % (name, "; ".join(problems)))
finally:
    for m in reversed(mounts):
        subprocess.run(["umount", m])
    shutil.rmtree(work, ignore_errors=True)

for s in skipped:
    print("SKIPPED", s)
print("%d cases, %d failed, %d skipped" % (len(cases), len(failures), len(skipped)))
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
PY
