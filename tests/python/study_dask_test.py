#!/usr/bin/env python3
"""formfinding.study here and on a real dask.distributed LocalCluster (2 worker processes): run by
CTest as  study_dask_test.py SOURCE_DIR FORMFIND OUT_DIR  (PYTHONPATH = the built module's folder).

 - the 12-case study of tests/cli/study_slurm_cli.sh: summary.csv here and on Dask equals
   `formfind study --jobs 1` (ignoring seconds), the returned table equals summary.csv, the case
   folders hold the same shells, a rerun resumes;
 - without pandas the table is a list of dicts; a study dict with base_dir works;
 - a case whose process is killed (as by the OOM killer) is recorded as failed, the other cases
   and both workers go on;
 - a closed client and a non-client are refused in one line, writing nothing;
 - the GIL is released while cases run.
Exits 77 (CTest: skipped) where dask.distributed is not installed."""
import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import formfinding

try:
    from distributed import Client, LocalCluster
except ImportError:
    print("SKIP: dask.distributed is not installed (Debian: python3-distributed)")
    sys.exit(77)

# The workers are new processes that import this file again (multiprocessing's spawn): everything
# that runs or writes is in main().
src = formfind = out = ""
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def study_dict(max_edge=0.6, rises=(1.0, 1.5, 2.0, 2.5, 3.0), loads=(1.0, 2.0)):
    return {"name": "dask-12", "base": os.path.join(src, "projects", "dome", "project.json"),
            "overrides": {"plan": {"outline": "outline.json", "max_edge": max_edge}, "method": "newton"},
            "cases": [{"name": "flips", "overrides": {"method": "flips", "rise": 2.0}},
                      {"name": "infeasible_H", "overrides": {"H": 0.5}}],
            "sweep": {"rise": list(rises), "loads.uniform": list(loads)}}


def write_json(path, value):
    import json
    with open(path, "w") as f:
        json.dump(value, f, indent=1)
    return path


def without_seconds(path):
    rows = list(csv.reader(open(path)))
    k = rows[0].index("seconds")
    return [r[:k] + r[k + 1:] for r in rows]


def cell(v):  # a table value as summary.csv writes it
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, bool) or type(v).__name__ == "bool_":
        return "true" if v else "false"
    if isinstance(v, float):
        return "%.17g" % v
    return str(v)


def table_rows(table):
    if isinstance(table, list):
        return [[cell(r[c]) for c in r] for r in table]
    return [[cell(v) for v in row] for row in table.itertuples(index=False)]


def table_equals_csv(table, path):
    rows = list(csv.reader(open(path)))
    header = list(table[0].keys()) if isinstance(table, list) else list(table.columns)
    return header == rows[0] and table_rows(table) == rows[1:]


def same_shells(a, b, names):
    return all(open(os.path.join(a, "cases", n, "vertices.csv"), "rb").read() ==
               open(os.path.join(b, "cases", n, "vertices.csv"), "rb").read() for n in names)


def kill_when_running(comm, stop):
    """Kills the first process named `comm` (SIGKILL); returns a list that then holds its pid."""
    killed = []

    def watch():
        while not stop.is_set():
            for pid in filter(str.isdigit, os.listdir("/proc")):
                try:
                    if open(f"/proc/{pid}/comm").read().strip() == comm:
                        os.kill(int(pid), signal.SIGKILL)
                        killed.append(int(pid))
                        return
                except OSError:
                    pass
            time.sleep(0.002)

    threading.Thread(target=watch, daemon=True).start()
    return killed


def main():
    global src, formfind, out
    src, formfind, out = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    study = write_json(os.path.join(out, "study12.json"), study_dict())
    ref = os.path.join(out, "jobs1")
    subprocess.run([formfind, "study", study, "-o", ref, "--jobs", "1"], check=True, stdout=subprocess.DEVNULL)
    names = [r[0] for r in list(csv.reader(open(os.path.join(ref, "summary.csv"))))[1:]]
    check(len(names) == 12, "the reference study has 12 cases")

    # Here, without a client.
    here = os.path.join(out, "here")
    t = formfinding.study(study, here, jobs=1)
    check(type(t).__name__ == "DataFrame" and len(t) == 12, "study() returns a 12-row DataFrame")
    check(without_seconds(os.path.join(here, "summary.csv")) == without_seconds(os.path.join(ref, "summary.csv")),
          "summary.csv here equals formfind study --jobs 1 (ignoring seconds)")
    check(table_equals_csv(t, os.path.join(here, "summary.csv")), "the table equals summary.csv, cell by cell")
    sys.modules["pandas"] = None  # import pandas now fails
    rows = formfinding.study(study_dict(), os.path.join(out, "dict"), base_dir=src, jobs=2)
    del sys.modules["pandas"]
    check(isinstance(rows, list) and len(rows) == 12 and rows[1]["case"] == "infeasible_H" and
          rows[1]["converged"] is False and "infeasible" in rows[1]["error"],
          "without pandas: a list of dicts (study dict with base_dir)")

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        dask_dir = os.path.join(out, "dask")
        start = time.time()
        t = formfinding.study(study, dask_dir, client=client)
        print(f"12 cases on 2 Dask workers: {time.time() - start:.2f} s", flush=True)
        check(len(t) == 12 and table_equals_csv(t, os.path.join(dask_dir, "summary.csv")),
              "Dask: the table equals its summary.csv")
        check(without_seconds(os.path.join(dask_dir, "summary.csv")) ==
              without_seconds(os.path.join(ref, "summary.csv")),
              "Dask: summary.csv equals formfind study --jobs 1 (ignoring seconds)")
        check(same_shells(dask_dir, ref, [n for n in names if n != "infeasible_H"]),
              "Dask: every case folder holds formfind's shell (vertices.csv byte for byte)")
        probe = os.path.join(dask_dir, "cases", "rise-2_loads.uniform-2", "vertices.csv")
        before = os.stat(probe).st_mtime_ns
        t2 = formfinding.study(study, dask_dir, client=client)
        kept = [(a, b) for a, b, c in zip(t["seconds"], t2["seconds"], t["case"]) if c != "infeasible_H"]
        check(os.stat(probe).st_mtime_ns == before and all(a == b for a, b in kept),
              "Dask: a rerun resumes (files and rows of the complete cases kept)")

        # A case whose process dies: recorded as failed; the others and both workers go on.
        fine = write_json(os.path.join(out, "fine.json"), study_dict(0.12, rises=(2.0, 3.0), loads=(1.0,)))
        stop = threading.Event()
        victim = 3  # rise-3_loads.uniform-1
        killed = kill_when_running(f"ff-case-{victim}", stop)
        t3 = formfinding.study(fine, os.path.join(out, "killed"), client=client)
        stop.set()
        row = t3.iloc[victim]
        check(len(killed) == 1, "the test found the case's process and killed it")
        check(row["case"] == "rise-3_loads.uniform-1" and not row["converged"] and
              row["error"] == "the case's process died: signal 9 (Killed)",
              f"the killed case is failed with the cause ({row['error']})")
        check(bool(t3.iloc[0]["converged"]) and bool(t3.iloc[2]["converged"]), "the other cases converged")
        check(len(client.scheduler_info()["workers"]) == 2, "both workers are still up")

    # A closed client (and something that is no client) is refused in one line, writing nothing.
    for bad, what in ((client, "a closed client"), ("tcp://nowhere", "a string")):
        target = os.path.join(out, "refused")
        try:
            formfinding.study(study, target, client=bad)
            check(False, f"{what} is refused")
        except formfinding.Error as e:
            check("\n" not in str(e) and not os.path.exists(target), f"{what} is refused in one line: {e}")

    # The GIL is released while the cases run: this thread keeps running meanwhile.
    ticks = [0]
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    start = time.time()
    formfinding.study(fine, os.path.join(out, "gil"), jobs=1)
    elapsed = time.time() - start
    done.set()
    ticker.join()
    check(ticks[0] > 0.3 * elapsed / 0.0011, f"another thread ran during the study ({ticks[0]} ticks in {elapsed:.2f} s)")


if __name__ == "__main__":
    main()
    print(f"{len(failures)} failure(s)")
    sys.exit(1 if failures else 0)
