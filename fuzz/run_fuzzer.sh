#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time:
#   bash run_fuzzer.sh FUZZER SEED_DIR REGRESSION_DIR WORK_DIR SECONDS [RANDOM_SEED (default 0: random)]
# New inputs go to WORK_DIR/corpus (never into the source tree); a crash, leak, sanitizer report,
# timeout (> 10 s per input) or memory blow-up (> 2 GB) fails the test and leaves the input in
# WORK_DIR (crash-*, leak-*, timeout-*, oom-*): add it to the catalogue (tests/bad_inputs/).
set -euo pipefail
fuzzer=$1 seeds=$2 regressions=$3 work=$4 seconds=$5 seed=${6:-0}
rm -rf "$work"
mkdir -p "$work/corpus"
dirs=("$work/corpus" "$seeds")
[[ -d "$regressions" ]] && dirs+=("$regressions")
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
set +e
"$fuzzer" -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$work/" "${dirs[@]}" > "$work/log.txt" 2>&1
rc=$?
set -e
grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+ *DONE" "$work/log.txt" || true
if [[ $rc -ne 0 ]]; then
  tail -60 "$work/log.txt"
  echo "$(basename "$fuzzer"): FAILED (exit $rc); artifacts: $(ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | tr '\n' ' ')"
  exit 1
fi
echo "$(basename "$fuzzer"): no crash in ${seconds} s"
