#!/usr/bin/env bash
# A 48-case study (the dome of projects/dome on a plan meshed at MAX_EDGE, newton, rise 1-3.5 x
# uniform load 1-4.5) run by `formfind study --jobs 1`, `--jobs 2` and `--jobs 2 --isolate` (each
# case in a forked child, as the Slurm tasks and the Dask workers run them), as a Slurm array on a
# one-node cluster started here (tests/support/local_slurm.sh; one task per case, then 2 tasks of
# 24 cases) and on a Dask LocalCluster of 2 worker processes. Prints one markdown row per run:
#   wall s             from the command's start to summary.csv written (Slurm: until squeue is empty)
#   cases s            the sum of the summary's seconds column (each case's own solve and files)
#   overhead/case ms   (slots x wall - cases s) / 48 with slots = 1 for --jobs 1, else 2: the
#                      slot time per case not spent in the case (scheduling, process start, merge)
# and the load average (uptime) after each run. Needs root for Slurm (else those rows are left
# out, saying why) and python3-distributed for Dask.
# Usage: bash bench/study_cluster_bench.sh BUILD_DIR [MAX_EDGE...]   (default MAX_EDGE: 0.6 0.15)
set -u
BUILD=$(cd "$1" && pwd)
shift
SRC=$(cd "$(dirname "$0")/.." && pwd)
FF=$BUILD/bin/formfind
EDGES=("$@")
[ ${#EDGES[@]} -eq 0 ] && EDGES=(0.6 0.15)
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
WORK=$(mktemp -d /tmp/ff-cluster-bench.XXXXXX)
chmod 755 "$WORK"
# shellcheck source=../tests/support/local_slurm.sh
source "$SRC/tests/support/local_slurm.sh"
trap 'local_slurm_stop; rm -rf "$WORK"' EXIT

now() { date +%s.%N; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
row() {  # row NAME EDGE SLOTS START END SUMMARY_DIR
  "$PY" - "$@" "$(load)" <<'PY'
import csv, sys
name, edge, slots, start, end, folder, load = sys.argv[1:]
rows = list(csv.DictReader(open(folder + "/summary.csv")))
wall = float(end) - float(start)
cases = sum(float(r["seconds"]) for r in rows)
ok = sum(r["converged"] == "true" for r in rows)
print(f"| {edge} | {name} | {len(rows)} ({ok} converged) | {wall:.2f} | {cases:.2f} | "
      f"{1000 * (int(slots) * wall - cases) / len(rows):.0f} | {load} |", flush=True)
PY
}
slurm_run() {  # slurm_run NAME EDGE STUDY OUT [formfind options...]
  local name=$1 edge=$2 study=$3 out=$4 start
  shift 4
  start=$(now)
  "$FF" study "$study" -o "$out" --slurm "$@" > "$out.log" 2>&1 || { cat "$out.log"; return 1; }
  local_slurm_wait_idle 3600
  row "$name" "$edge" 2 "$start" "$(now)" "$out"
}

# The Dask run is a file: the workers (multiprocessing's spawn) import the main module again.
cat > "$WORK/dask_run.py" <<'PY'
import sys, time
import formfinding
from distributed import Client, LocalCluster
if __name__ == "__main__":
    study, out = sys.argv[1:]
    t0 = time.time()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        up = time.time() - t0
        start = time.time()
        formfinding.study(study, out, client=client)
        print(f"{start} {time.time()} {up:.1f}")
PY
slurm_up=0
mkdir -p "$WORK/cluster"
if local_slurm_start "$WORK/cluster"; then slurm_up=1; else echo "(no Slurm rows: $LOCAL_SLURM_WHY)"; fi
echo "| max_edge m | run | cases | wall s | cases s | overhead/case ms | load average |"
echo "|---:|---|---:|---:|---:|---:|---|"
for edge in "${EDGES[@]}"; do
  study=$WORK/study-$edge.json
  cat > "$study" <<EOF
{"name": "bench-48", "base": "$SRC/projects/dome/project.json",
 "overrides": {"plan": {"outline": "outline.json", "max_edge": $edge}, "method": "newton"},
 "sweep": {"rise": [1.0, 1.5, 2.0, 2.5, 3.0, 3.5], "loads.uniform": [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]}}
EOF
  for jobs in 1 2; do
    start=$(now)
    "$FF" study "$study" -o "$WORK/jobs$jobs-$edge" --jobs $jobs > /dev/null
    row "formfind study --jobs $jobs" "$edge" $jobs "$start" "$(now)" "$WORK/jobs$jobs-$edge"
  done
  start=$(now)
  "$FF" study "$study" -o "$WORK/isolate-$edge" --jobs 2 --isolate > /dev/null
  row "formfind study --jobs 2 --isolate" "$edge" 2 "$start" "$(now)" "$WORK/isolate-$edge"
  if [ $slurm_up -eq 1 ]; then
    slurm_run "Slurm array, 48 tasks of 1 case" "$edge" "$study" "$WORK/slurm48-$edge"
    slurm_run "Slurm array, 2 tasks of 24 cases" "$edge" "$study" "$WORK/slurm2-$edge" --shards 2
  fi
  PYTHONPATH=$BUILD/python "$PY" "$WORK/dask_run.py" "$study" "$WORK/dask-$edge" > "$WORK/dask-$edge.row" \
    2> "$WORK/dask-$edge.err"
  if read -r start end up < "$WORK/dask-$edge.row"; then
    row "Dask LocalCluster, 2 workers (cluster start $up s not counted)" "$edge" 2 "$start" "$end" "$WORK/dask-$edge"
  else
    echo "(no Dask row: $(tail -1 "$WORK/dask-$edge.err"))"
  fi
done
