#!/usr/bin/env bash
# End-to-end test of `formfind study --slurm` on a real Slurm cluster started here
# (tests/support/local_slurm.sh: munged, slurmctld and slurmd on localhost, one node, 2 CPUs):
#  - bad input without a cluster: sbatch missing, more shards than cases, an option formfind sets
#    itself: one line each, exit 1, the output folder not created; --dry-run writes only the scripts;
#  - a 12-case study as an array of 3 tasks plus the merge job, task 1 made to fail (its summary
#    folder is a file); the merge still runs (afterany) and names the 4 missing cases;
#  - a second submission while the first is queued is refused; after the failure it resubmits
#    shard 1 alone, and the merged summary.csv equals `formfind study --jobs 1` (ignoring seconds).
# Exits 77 (CTest: skipped), saying why, where the daemons cannot start; stops them at the end.
# Usage: bash study_slurm_cli.sh /path/to/formfind /path/to/source
set -u
FF=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$2
WORK=$(mktemp -d /tmp/ff-slurm-test.XXXXXX)
chmod 755 "$WORK"  # munged's socket lives below it
# shellcheck source=../support/local_slurm.sh
source "$SRC/tests/support/local_slurm.sh"
trap 'local_slurm_stop; rm -rf "$WORK"' EXIT
fail=0
check() {  # check "description" command...
  local what=$1; shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; fail=1; fi
}
one_line_error() {  # LOG: exactly one line, starting "formfind study: "
  test "$(wc -l < "$1")" -eq 1 && grep -q '^formfind study: ' "$1"
}
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
strip_seconds() {  # summary.csv without its seconds column
  "$PY" -c 'import csv,sys
r=list(csv.reader(open(sys.argv[1]))); k=r[0].index("seconds")
w=csv.writer(sys.stdout)
for row in r: w.writerow(row[:k]+row[k+1:])' "$1"
}

STUDY=$WORK/study12.json
cat > "$STUDY" <<EOF
{"name": "slurm-12", "base": "$SRC/projects/dome/project.json",
 "overrides": {"plan": {"outline": "outline.json", "max_edge": 0.6}, "method": "newton"},
 "cases": [{"name": "flips", "overrides": {"method": "flips", "rise": 2.0}},
           {"name": "infeasible_H", "overrides": {"H": 0.5}}],
 "sweep": {"rise": [1.0, 1.5, 2.0, 2.5, 3.0], "loads.uniform": [1.0, 2.0]}}
EOF
"$FF" study "$STUDY" -o "$WORK/jobs1" --jobs 1 > "$WORK/jobs1.log" 2>&1
check "the reference run (--jobs 1) exits 0" test $? -eq 0

# 1. Bad input, no cluster needed.
env PATH="$WORK/nothing" "$FF" study "$STUDY" -o "$WORK/bad1" --slurm > "$WORK/bad1.log" 2>&1
check "--slurm without sbatch exits 1" test $? -eq 1
check "  with one line naming sbatch" one_line_error "$WORK/bad1.log"
check "  (says sbatch is not on PATH)" grep -q 'needs sbatch, which is not on PATH' "$WORK/bad1.log"
check "  and writes nothing" test ! -e "$WORK/bad1"
"$FF" study "$STUDY" -o "$WORK/bad2" --slurm --shards 13 > "$WORK/bad2.log" 2>&1
check "--shards 13 for 12 cases exits 1" test $? -eq 1
check "  with one line naming both counts" one_line_error "$WORK/bad2.log"
check "  (--shards 13, 12 cases)" grep -q -- '--shards 13 is more than the study.s 12 case' "$WORK/bad2.log"
check "  and writes nothing" test ! -e "$WORK/bad2"
"$FF" study "$STUDY" -o "$WORK/bad3" --slurm --slurm-opts="--array=0-99" > "$WORK/bad3.log" 2>&1
check "--slurm-opts setting --array exits 1 with one line, writing nothing" \
  bash -c "test $? -eq 1 && grep -q 'must not set --array' '$WORK/bad3.log' && test ! -e '$WORK/bad3'"
"$FF" study "$STUDY" -o "$WORK/dry" --slurm --dry-run --shards 3 --slurm-opts "--time=5" > "$WORK/dry.log" 2>&1
check "--dry-run exits 0" test $? -eq 0
check "  writes study.sbatch (array 0-2, --time=5) and merge.sbatch" \
  bash -c "grep -q '^#SBATCH --array=0-2$' '$WORK/dry/slurm/study.sbatch' && grep -q '^#SBATCH --time=5$' '$WORK/dry/slurm/merge.sbatch'"
check "  and runs no case" test ! -e "$WORK/dry/cases"
[ $fail -eq 0 ] || exit 1

# 2. The cluster.
mkdir -p "$WORK/cluster"
start=$(date +%s.%N)
if ! local_slurm_start "$WORK/cluster"; then
  echo "SKIP: the Slurm daemons cannot run here: $LOCAL_SLURM_WHY"
  exit 77
fi
echo "slurmctld, slurmd and munged up in $("$PY" -c "print(round($(date +%s.%N) - $start, 1))") s"
OUT=$WORK/out
"$FF" study "$STUDY" -o "$OUT" --slurm --shards 3 --slurm-opts="--hold" > "$WORK/submit1.log" 2>&1
rc=$?
cat "$WORK/submit1.log"
check "first submission exits 0" test $rc -eq 0
array1=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["array_job"])' "$OUT/slurm/jobs.json")
merge1=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["merge_job"])' "$OUT/slurm/jobs.json")
check "it submitted an array of 3 tasks and a merge job ($array1, $merge1)" \
  grep -q "submitted array job $array1 (3 task(s)) and merge job $merge1" "$WORK/submit1.log"
"$FF" study "$STUDY" -o "$OUT" --slurm --shards 3 > "$WORK/submit-busy.log" 2>&1
check "a submission while those jobs are queued exits 1 in one line" \
  bash -c "test $? -eq 1 && grep -q 'still queued or running' '$WORK/submit-busy.log' && test \$(wc -l < '$WORK/submit-busy.log') -eq 1"
# Task 1 fails: its summary folder cannot be made.
mkdir -p "$OUT/slurm/shards" && echo "in the way" > "$OUT/slurm/shards/1"
scontrol release "$array1" "$merge1"
local_slurm_wait_idle 90
check "every job ended within 90 s" test -z "$(squeue --noheader)"
check "task 1 failed" bash -c "scontrol show job ${array1}_1 | grep -q 'JobState=FAILED'"
check "tasks 0 and 2 completed" \
  bash -c "scontrol show job ${array1}_0 | grep -q 'JobState=COMPLETED' && scontrol show job ${array1}_2 | grep -q 'JobState=COMPLETED'"
check "the merge ran after the failure and names 4 missing cases" grep -q '4 case(s) missing' "$OUT/slurm/logs/merge-$merge1.out"
check "the partial summary has the 8 other cases" test "$(($(wc -l < "$OUT/summary.csv") - 1))" -eq 8

# 3. Resubmission: only shard 1.
rm "$OUT/slurm/shards/1"
"$FF" study "$STUDY" -o "$OUT" --slurm --shards 3 > "$WORK/submit2.log" 2>&1
rc=$?
cat "$WORK/submit2.log"
check "the resubmission exits 0" test $rc -eq 0
check "and runs only shard 1's 4 cases" grep -q '4 case(s) to run in 1 task(s) (shards 1)' "$WORK/submit2.log"
array2=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["array_job"])' "$OUT/slurm/jobs.json")
local_slurm_wait_idle 90
check "its jobs ended within 90 s" test -z "$(squeue --noheader)"
check "the array was task 1 alone" bash -c "ls '$OUT/slurm/logs' | grep '^${array2}_' | tr '\n' ' ' | grep -qx '${array2}_1.out '"
check "summary.csv equals formfind study --jobs 1 (ignoring seconds)" \
  diff <(strip_seconds "$WORK/jobs1/summary.csv") <(strip_seconds "$OUT/summary.csv")
check "the case folders hold the same shells" \
  bash -c "for c in flips rise-2_loads.uniform-2 rise-1.5_loads.uniform-1; do cmp -s '$WORK/jobs1/cases/'\$c/vertices.csv '$OUT/cases/'\$c/vertices.csv || exit 1; done"
check "the infeasible case is failed with its message" grep -q '^infeasible_H,.*,false,.*infeasible' "$OUT/summary.csv"

exit $fail
