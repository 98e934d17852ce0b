#!/usr/bin/env bash
# Runs fuzz targets (built in BUILD/tests/fuzz) for SECONDS each, JOBS at a time:
#   tests/fuzz/run.sh BUILD SECONDS JOBS TARGET...
# Each starts from a copy of its checked-in corpus (tests/fuzz/corpus/<target>) in
# BUILD/fuzz/<target>/corpus, so new inputs never land in the source tree, and writes a crash
# input to BUILD/fuzz/<target>/. Prints one line per target (executions, coverage, features,
# corpus size, peak memory) and fails when any target found a crash, naming the input.
set -uo pipefail
build=$1 seconds=$2 jobs=$3
shift 3
src=$(cd "$(dirname "$0")" && pwd)
out=$build/fuzz
mkdir -p "$out"

run_one() {
  local t=$1 dir=$out/$1
  mkdir -p "$dir/corpus"
  cp -n "$src/corpus/$t/"* "$dir/corpus/" 2>/dev/null
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$2" -timeout=20 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" >"$dir/log" 2>&1
  echo $? >"$dir/rc"
}
export -f run_one
export out src build
printf '%s\n' "$@" | xargs -P "$jobs" -I{} bash -c 'run_one {} '"$seconds"

status=0
printf '%-16s %12s %8s %8s %8s %8s %s\n' target executions cov ft corpus rss_mb result
for t in "$@"; do
  dir=$out/$t
  rc=$(cat "$dir/rc" 2>/dev/null || echo 3)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$dir/log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$dir/log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  n=$(find "$dir/corpus" -type f | wc -l)
  result=ok
  if [ "$rc" != 0 ]; then
    status=1
    crash=$(ls "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-* 2>/dev/null | head -1)
    result="FAILED (exit $rc${crash:+, input $crash}; log $dir/log)"
  fi
  printf '%-16s %12s %8s %8s %8s %8s %s\n' "$t" "${execs:--}" "${cov:--}" "${ft:--}" "$n" \
    "${rss:--}" "$result"
done
exit $status
