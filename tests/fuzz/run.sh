#!/usr/bin/env bash
# Runs fuzz targets (built in BUILD/tests/fuzz) for SECONDS each, JOBS at a time:
#   tests/fuzz/run.sh BUILD SECONDS JOBS TARGET...
# SECONDS is wall time, or, with FUZZ_CLOCK=cpu, CPU time (user + system) of the fuzzer process:
# a watcher interrupts it once it has used that much, so a target niced behind other work still
# gets its full budget. Each starts from a copy of its checked-in corpus (tests/fuzz/corpus/<target>)
# in BUILD/fuzz/<target>/corpus, so new inputs never land in the source tree, and writes a crash
# input to BUILD/fuzz/<target>/. Prints one line per target (executions, coverage, features,
# corpus size, peak memory, CPU and wall seconds) and fails when any target found a crash, naming
# the input. FUZZ_TIMEOUT (seconds, default 20) is libFuzzer's per-input wall-clock limit: raise it
# when the fuzzers run niced behind other work, where a slow input is not a hang.
set -uo pipefail
build=$1 seconds=$2 jobs=$3
shift 3
clock=${FUZZ_CLOCK:-wall}
case $clock in wall | cpu) ;; *)
  echo "run.sh: FUZZ_CLOCK must be wall or cpu, not '$clock'" >&2
  exit 2
  ;;
esac
src=$(cd "$(dirname "$0")" && pwd)
out=$build/fuzz
mkdir -p "$out"

# CPU seconds (user + system) used so far by process $1, from /proc/$1/stat.
cpu_seconds() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) } # fields after the command name, which may hold spaces
  read -r -a f <<<"$stat"
  echo $(((f[11] + f[12]) / $(getconf CLK_TCK)))
}

run_one() {
  local t=$1 dir=$out/$1 limit=$2 start pid used=0 rc
  mkdir -p "$dir/corpus"
  rm -f "$dir/rc" "$dir/cpu_s" "$dir/wall_s"
  cp -n "$src/corpus/$t/"* "$dir/corpus/" 2>/dev/null
  # Under the CPU clock the wall limit is only a backstop for a process that never gets the CPU.
  [ "$clock" = cpu ] && limit=$((seconds * 20))
  start=$(date +%s)
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$limit" -timeout="${FUZZ_TIMEOUT:-20}" -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" >"$dir/log" 2>&1 &
  pid=$!
  if [ "$clock" = cpu ]; then
    while kill -0 "$pid" 2>/dev/null; do
      used=$(cpu_seconds "$pid") || break
      if [ "$used" -ge "$seconds" ]; then
        kill -INT "$pid"
        break
      fi
      sleep 5
    done
  fi
  wait "$pid"
  rc=$?
  # libFuzzer exits 72 when interrupted; it printed its final stats first. That is our stop.
  [ "$clock" = cpu ] && [ "$rc" = 72 ] && [ "$used" -ge "$seconds" ] && rc=0
  echo "$used" >"$dir/cpu_s"
  echo $(($(date +%s) - start)) >"$dir/wall_s"
  echo "$rc" >"$dir/rc"
}
export -f run_one cpu_seconds
export out src build seconds clock
printf '%s\n' "$@" | xargs -P "$jobs" -I{} bash -c 'run_one {} '"$seconds"

status=0
printf '%-16s %12s %8s %8s %8s %8s %7s %7s %s\n' target executions cov ft corpus rss_mb cpu_s \
  wall_s result
for t in "$@"; do
  dir=$out/$t
  rc=$(cat "$dir/rc" 2>/dev/null || echo 3)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$dir/log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$dir/log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  n=$(find "$dir/corpus" -type f | wc -l)
  cpu=$(cat "$dir/cpu_s" 2>/dev/null)
  [ "$clock" = wall ] && cpu=-
  result=ok
  if [ "$rc" != 0 ]; then
    status=1
    crash=$(ls "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-* 2>/dev/null | head -1)
    result="FAILED (exit $rc${crash:+, input $crash}; log $dir/log)"
  fi
  printf '%-16s %12s %8s %8s %8s %8s %7s %7s %s\n' "$t" "${execs:--}" "${cov:--}" "${ft:--}" "$n" \
    "${rss:--}" "${cpu:--}" "$(cat "$dir/wall_s" 2>/dev/null || echo -)" "$result"
done
exit $status
