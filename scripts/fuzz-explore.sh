#!/usr/bin/env bash
# Explores one libFuzzer target with a random seed for a time budget, then grows the committed corpus:
#   bash scripts/fuzz-explore.sh TARGET SECONDS        (TARGET: mesh_fuzzer, csv_fuzzer, ...; "all" = every one in turn)
# Builds its target in build-sanitize/ first (clang, ASan + UBSan: the test command's second tree). The run starts from
# fuzz/corpus/TARGET and fuzz/regressions/TARGET and keeps going after a finding (fork mode). Then:
#   - the new inputs that add coverage are merged, minimised (-merge=1), into fuzz/corpus/TARGET;
#   - every finding (crash, leak, timeout, out of memory) is copied into fuzz/regressions/TARGET,
#     where CI's replay step (ctest -L fuzz) runs it from then on.
# Exit 0 when nothing was found, 1 when there are findings: fix them, add them to the bad-input
# catalogue (tests/bad_inputs/) where a user could meet them, and commit corpus and regressions.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: fuzz-explore.sh TARGET SECONDS}
seconds=${2:?usage: fuzz-explore.sh TARGET SECONDS}
build=${FF_FUZZ_BUILD:-build-sanitize}
targets=(project_file_fuzzer outline_fuzzer csv_fuzzer load_map_fuzzer mesh_fuzzer)
if [[ $target == all ]]; then
  status=0
  for t in "${targets[@]}"; do bash "$0" "$t" "$seconds" || status=1; done
  exit $status
fi
[[ " ${targets[*]} " == *" $target "* ]] || { echo "unknown fuzz target '$target' (one of: ${targets[*]}, all)" >&2; exit 2; }
[[ -f $build/CMakeCache.txt ]] || bash scripts/configure-sanitize.sh "$build" > /dev/null
cmake --build "$build" -j"${FF_JOBS:-2}" --target "$target" > /dev/null
fuzzer=$build/bin/$target
corpus=fuzz/corpus/$target regressions=fuzz/regressions/$target
work=$build/explore/$target
rm -rf "$work"
mkdir -p "$work/new" "$work/start" "$regressions"
# The run reads copies: libFuzzer's fork mode also writes into the corpus folders it is given, and
# only the minimised merge below may add to the committed corpus.
cp "$corpus"/* "$work/start/"
cp "$regressions"/* "$work/start/" 2>/dev/null || true
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
seed=$(( (RANDOM << 15 | RANDOM) + 1 ))
echo "$target: exploring for $seconds s with seed $seed"
set +e
"$fuzzer" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -seed="$seed" -max_total_time="$seconds" \
  -timeout=10 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$work/" \
  "$work/new" "$work/start" > "$work/explore.log" 2>&1
set -e
before=$(find "$corpus" -type f | wc -l)
"$fuzzer" -merge=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 "$corpus" "$work/new" "$work/start" > "$work/merge.log" 2>&1 || {
  tail -20 "$work/merge.log"; echo "$target: the merge failed (log: $work/merge.log)" >&2; exit 1; }
after=$(find "$corpus" -type f | wc -l)
finds=()
for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
  [[ -f $f ]] || continue
  cp "$f" "$regressions/"
  finds+=("$regressions/$(basename "$f")")
done
echo "$target: $((after - before)) new corpus inputs (now $after), ${#finds[@]} findings (log: $work/explore.log)"
if [[ ${#finds[@]} -gt 0 ]]; then
  printf '  %s\n' "${finds[@]}"
  exit 1
fi
