#!/usr/bin/env bash
# Replays one libFuzzer target over every committed input, once each, in a fixed order:
#   bash replay.sh FUZZER CORPUS_DIR REGRESSION_DIR WORK_DIR
# Deterministic (no mutation, no time budget): the same inputs run on every machine, so CI turns
# red only when the code changed. A crash, leak, sanitizer report, timeout (> 10 s per input) or
# memory blow-up (> 2 GB) fails the test and leaves the input in WORK_DIR (crash-*, leak-*, ...).
# Exploration (random seeds, a time budget, new inputs) is scripts/fuzz-explore.sh.
set -euo pipefail
fuzzer=$1 corpus=$2 regressions=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
inputs=()
for d in "$corpus" "$regressions"; do
  [[ -d "$d" ]] || continue
  while IFS= read -r -d '' f; do inputs+=("$f"); done < <(find "$d" -type f -print0 | sort -z)
done
if [[ ${#inputs[@]} -eq 0 ]]; then
  echo "$(basename "$fuzzer"): no inputs in $corpus or $regressions" >&2
  exit 1
fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
set +e
"$fuzzer" -runs=1 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$work/" "${inputs[@]}" > "$work/log.txt" 2>&1
rc=$?
set -e
ran=$(grep -c '^Executed ' "$work/log.txt" || true)
if [[ $rc -ne 0 || $ran -ne ${#inputs[@]} ]]; then
  tail -60 "$work/log.txt"
  echo "$(basename "$fuzzer"): FAILED (exit $rc) after $ran of ${#inputs[@]} inputs; last input: $(grep '^Running: ' "$work/log.txt" | tail -1 | cut -c10-)"
  exit 1
fi
echo "$(basename "$fuzzer"): ${#inputs[@]} inputs replayed, no finding"
