#!/usr/bin/env bash
# The C++ package as an outside project sees it (run by ctest as `package_consumer`): install
# beyond from BUILD_DIR into a fresh prefix, build examples/custom_agent against it with
# find_package(beyond), and evaluate the example's own registered agent on a small generated set.
# Usage: .ci/package_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
src=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/lib/cmake/beyond/beyondConfig.cmake"
cmake -S "$src/examples/custom_agent" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/example" -j 2 >/dev/null
beyond="$work/prefix/bin/beyond"
"$beyond" -q gen-scenes --out "$work/datasets/demo" --count 2 --train 1 --seed 1
"$beyond" -q gen-episodes --scenes "$work/datasets/demo" --split test \
  --spec "$src/tests/fixtures/golden/spec.json" --out "$work/episodes" --seed 1 >/dev/null
"$work/example/custom_agent" "$work/episodes/set0" "$work/datasets" "$work/run"
# The run is an ordinary beyond run: the report reads it under the example's pipeline name.
"$beyond" -q report --runs "$work/run" --out "$work/report" --no-plots --no-maps --no-scene-stats \
  --format json >/dev/null
grep -q '"zigzag"' "$work/report/"*.json "$work/report/"*/*.json 2>/dev/null
echo "package_consumer: ok"
