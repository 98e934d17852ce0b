#!/usr/bin/env bash
# beyond slurm on a real Slurm (run by `make test-slurm` and by CI): installs slurm-wlm and munge
# from Debian when missing, starts munged, slurmctld and slurmd for one node on localhost with a
# generated slurm.conf, submits a 4-shard array on a small episode set through
# `beyond slurm --submit`, waits, and checks that the merged report equals the report of a
# single-process run. Skips (exit 0, with the reason) only where the daemons cannot be started.
# Usage: .ci/slurm_test.sh BEYOND_BINARY WORK_DIR
set -uo pipefail
beyond=$(readlink -f "$1")
work=$2
src=$(cd "$(dirname "$0")/.." && pwd)
skip() { echo "slurm test SKIPPED: $*"; exit 0; }
fail() { echo "slurm test FAILED: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || skip "needs root to start munged, slurmctld and slurmd"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
     slurm-wlm munge >/dev/null) || skip "cannot install slurm-wlm and munge"
fi

rm -rf "$work"
mkdir -p "$work"/{state,spool,log,run}
host=$(hostname -s)
cpus=$(nproc)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT

# munge: a key of our own and a private socket.
mkdir -p "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/seed" \
  || skip "munged does not start here (see $work/munge/munged.log)"
pids+=("$(cat "$work/munge/munged.pid")")

cat > "$work/slurm.conf" <<CONF
ClusterName=beyond-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$work/log/slurmd.out" 2>&1 &
pids+=($!)
for i in $(seq 1 60); do
  state=$(sinfo -h -N -o '%t' 2>/dev/null | head -1)
  case "$state" in idle*|mix*|alloc*) break ;; esac
  sleep 1
done
case "$state" in
  idle*|mix*|alloc*) ;;
  *) skip "the daemons did not bring the node up (state '$state'; logs in $work/log)" ;;
esac
echo "slurm: node $host up ($cpus CPUs)"

# A small set: one house, 8 ObjectNav episodes per set.
"$beyond" -q gen-scenes --out "$work/datasets/demo" --count 2 --train 1 --seed 1 || fail "gen-scenes"
"$beyond" -q gen-episodes --scenes "$work/datasets/demo" --split test \
  --spec "$src/tests/fixtures/golden/spec.json" --out "$work/episodes" --seed 1 >/dev/null || fail "gen-episodes"
report_args="--no-plots --no-maps --no-scene-stats --format json,csv"

"$beyond" slurm --episodes "$work/episodes/set0" --pipeline frontier --out "$work/slurm-run" \
  --scenes-dir "$work/datasets" --shards 4 --cpus 1 --time 00:20:00 --partition test \
  --eval-args "--seed 1" --report-args "$report_args" --submit || fail "beyond slurm --submit"

# Wait for the array and the report job.
for i in $(seq 1 600); do
  [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -o %i)" ] || fail "jobs still queued after 10 minutes: $(squeue)"
[ -f "$work/slurm-run/report/tables/metrics.json" ] || fail "no merged report (logs: $work/slurm-run/slurm/logs)"
n=$(cat "$work"/slurm-run/shards/*/results.jsonl | wc -l)
[ "$n" = 8 ] || fail "the shards hold $n result lines, not 8"

# A task that died mid-run (its last episode lost, half a line written) and is resubmitted:
# --resume completes its shard without losing or repeating an episode.
shard=$work/slurm-run/shards/2-of-4/results.jsonl
head -n 1 "$shard" > "$shard.cut" && mv "$shard.cut" "$shard"
printf '{"scene_id": "demo/house_0' >> "$shard"
sbatch --wait --array=2 "$work/slurm-run/slurm/eval.sbatch" >/dev/null || fail "resubmitting task 2"
n=$(cat "$work"/slurm-run/shards/*/results.jsonl | wc -l)
[ "$n" = 8 ] || fail "after the resubmitted task the shards hold $n result lines, not 8"
dups=$(cat "$work"/slurm-run/shards/*/results.jsonl | python3 -c 'import sys, json, collections; c = collections.Counter((j["scene_id"], j["episode_id"]) for j in map(json.loads, sys.stdin)); print(sum(v > 1 for v in c.values()))')
[ "$dups" = 0 ] || fail "$dups episode(s) repeated after the resubmission"
"$beyond" -q report --runs "$work/slurm-run/shards" --out "$work/slurm-run/report" $report_args || fail "report after the resubmission"

# The same run in one process.
"$beyond" -q eval --episodes "$work/episodes/set0" --pipeline frontier --out "$work/single/frontier" \
  --scenes-dir "$work/datasets" --seed 1 >/dev/null || fail "single-process eval"
"$beyond" -q report --runs "$work/single" --out "$work/single-report" $report_args || fail "single report"
for f in $(cd "$work/single-report" && find tables -type f | sort); do
  cmp -s "$work/single-report/$f" "$work/slurm-run/report/$f" || fail "merged $f differs from the single-process run"
done
sort "$work"/slurm-run/shards/*/results.jsonl > "$work/sharded.jsonl"
sort "$work/single/frontier/results.jsonl" > "$work/single.jsonl"
cmp -s "$work/sharded.jsonl" "$work/single.jsonl" || fail "sharded result lines differ from the single-process run"
echo "slurm test passed: 4 shards merged, report and result lines identical to the single-process run"
