#!/usr/bin/env bash
# The thesis' evaluation protocol, end to end, for one pipeline: Sets 0-2 of
# episodes/specs/thesis.json (8 classes x 2^10 episodes per set and scene: 2^13 per set and
# scene) on the demo's test houses (datasets/demo, split test: 4 houses), generated, then
# evaluated with `beyond eval` on THREADS threads. Prints, per set and in total: episodes,
# agent steps, wall seconds (generation and evaluation apart), episodes/s, steps/s, and
# success / SPL / SoftSPL; with --per-class N < 1024 also the evaluation time projected to the
# full protocol, set by set: the time outside the episode loops (scene loading, goal fields) as
# measured, plus the episode loops' time x 1024 / N.
#
# Speed is also given as a ratio to a reference pipeline run on the same episodes in the same
# run (--reference, default oracle: rendering and the task, nearly no agent; none: skip it), as
# this machine's speed varies from run to run.
#
# Usage: bench/thesis_protocol.sh [--pipeline P] [--per-class N] [--threads T] [--out DIR]
#          [--beyond BIN] [--seed S] [--reference P|none]
#   defaults: frontier, 1024 (the thesis), 2, /tmp/beyond_thesis_protocol, build/bin/beyond, 1,
#   oracle
#   The houses come from `make demo` (datasets/demo); run it first.
# Example (a 1/32 run and its projection, a few minutes):
#   bench/thesis_protocol.sh --per-class 32
set -euo pipefail

pipeline=frontier per_class=1024 threads=2 out=/tmp/beyond_thesis_protocol seed=1 reference=oracle
root=$(cd "$(dirname "$0")/.." && pwd)
beyond=$root/build/bin/beyond
while [ $# -gt 0 ]; do
  case "$1" in
    --pipeline) pipeline=$2; shift 2 ;;
    --per-class) per_class=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --beyond) beyond=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --reference) reference=$2; shift 2 ;;
    -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "thesis_protocol: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case "$per_class" in ''|*[!0-9]*) echo "thesis_protocol: --per-class must be a positive integer" >&2; exit 2 ;; esac
[ "$per_class" -ge 1 ] || { echo "thesis_protocol: --per-class must be >= 1" >&2; exit 2; }
[ -x "$beyond" ] || { echo "thesis_protocol: $beyond not found (make build)" >&2; exit 2; }
[ -d "$root/datasets/demo" ] || { echo "thesis_protocol: datasets/demo not found (make demo)" >&2; exit 2; }

mkdir -p "$out"
spec=$out/spec.json
# The thesis spec without its Set 3 (the protocol's tables are Sets 0-2).
python3 - "$root/episodes/specs/thesis.json" "$spec" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
s["bins"] = [b for b in s["bins"] if b["name"] in ("set0", "set1", "set2")]
json.dump(s, open(sys.argv[2], "w"), indent=1)
EOF

now() { date +%s.%N; }
episodes=$out/episodes-$per_class
t0=$(now)
if [ ! -f "$episodes/.done" ]; then
  rm -rf "$episodes"
  "$beyond" -q gen-episodes --scenes "$root/datasets/demo" --split test --spec "$spec" \
    --per-class "$per_class" --out "$episodes" --seed "$seed" --threads "$threads" \
    --cache "$out/navmesh" >/dev/null
  touch "$episodes/.done"
fi
t_gen=$(python3 -c "print($(now) - $t0)")

printf '%-5s %9s %10s %9s %9s %9s %8s %7s %7s\n' set episodes steps eval_s episodes/s steps/s success spl softspl
total_s=0 total_eps=0 projected_s=0
for set in set0 set1 set2; do
  run=$out/runs-$per_class/$pipeline-$set
  rm -rf "$run"
  mkdir -p "$out/runs-$per_class"
  t1=$(now)
  "$beyond" -q eval --episodes "$episodes/$set" --pipeline "$pipeline" --out "$run" \
    --scenes-dir "$root/datasets" --threads "$threads" --seed "$seed" --cache "$out/navmesh" \
    --json >"$run.json"
  secs=$(python3 -c "print($(now) - $t1)")
  IFS=$'\t' read -r line proj <<<"$(python3 - "$run.json" "$secs" "$per_class" "$set" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
secs, n, name = float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
r = j["rows"][-1]
eps, steps = j["ran"], j["steps"]
print("%-5s %9d %10d %9.1f %9.2f %9.0f %8.3f %7.3f %7.3f\t%f" % (
    name, eps, steps, secs, eps / secs, steps / secs, r["success"], r["spl"], r["softspl"],
    (secs - j["episode_seconds"]) + j["episode_seconds"] * 1024.0 / n))
EOF
)"
  echo "$line"
  if [ "$reference" != none ]; then
    ref=$out/runs-$per_class/$reference-$set
    rm -rf "$ref"
    "$beyond" -q eval --episodes "$episodes/$set" --pipeline "$reference" --out "$ref" \
      --scenes-dir "$root/datasets" --threads "$threads" --seed "$seed" --cache "$out/navmesh" \
      --json >"$ref.json"
    python3 - "$run.json" "$ref.json" "$reference" <<'EOF'
import json, sys
p, r = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
rate = lambda j: j["steps"] / j["episode_seconds"] if j["episode_seconds"] > 0 else 0.0
print("      episode loops: %.0f steps/s; %s in the same run %.0f steps/s: ratio %.2f" %
      (rate(p), sys.argv[3], rate(r), rate(p) / rate(r) if rate(r) > 0 else 0.0))
EOF
  fi
  total_s=$(python3 -c "print($total_s + $secs)")
  total_eps=$((total_eps + $(python3 -c "import json; print(json.load(open('$run.json'))['ran'])")))
  projected_s=$(python3 -c "print($projected_s + $proj)")
done
python3 - "$t_gen" "$total_s" "$total_eps" "$projected_s" "$per_class" "$pipeline" "$threads" <<'EOF'
import sys
t_gen, t_eval, eps, proj, n, p, th = (float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]),
                                      float(sys.argv[4]), int(sys.argv[5]), sys.argv[6], sys.argv[7])
print("pipeline %s, %s threads, %d episodes (%d per class, set and scene)" % (p, th, eps, n))
print("generation %.1f s, evaluation %.1f s (%.2f episodes/s), total %.1f min" %
      (t_gen, t_eval, eps / t_eval, (t_gen + t_eval) / 60))
if n < 1024:
    print("projected evaluation of the full protocol (2^13 per set and scene, %d episodes): %.1f min"
          % (eps * 1024 // n, proj / 60))
EOF
