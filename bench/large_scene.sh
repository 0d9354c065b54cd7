#!/usr/bin/env bash
# The large-scene measurement of docs/performance.md: a synthetic town of
# FACES triangles and CAMERAS photographs (guidefield_large_scene), loaded as
# it is and simplified for the field (guidefield simplify), with peak memory
# and wall time of each step from /usr/bin/time, then one Phi timed by
# guidefield_bench on both.
#   bench/large_scene.sh BUILD_DIR [FACES] [CAMERAS] [WORK_DIR]
set -euo pipefail
build=${1:?usage: bench/large_scene.sh BUILD_DIR [FACES] [CAMERAS] [WORK_DIR]}
faces=${2:-5000000}
cameras=${3:-500}
work=${4:-$(mktemp -d)}
bin=$build/bin
pose=100,40,0   # on a street, looking along it
measure() {  # label, command...
  local label=$1; shift
  /usr/bin/time -f "$label: %e s wall, %M KB peak" "$@"
}
measure generate "$bin/guidefield_large_scene" --faces "$faces" --cameras "$cameras" --out "$work/town"
measure "load + tables + one Phi (full mesh)" "$bin/guidefield" eval --scene "$work/town/scene.json" --pose $pose --threads 1
measure "simplify + check" "$bin/guidefield" simplify --scene "$work/town/scene.json" --out "$work/town_field"
measure "load + tables + one Phi (simplified)" "$bin/guidefield" eval --scene "$work/town_field/scene.json" --pose $pose --threads 1
# One Phi at 160 x 120 on one core, against the bare Embree cast of the same rays.
for scene in town town_field; do
  echo "== $scene"
  GF_BENCH_SCENE=$work/$scene/scene.json "$bin/guidefield_bench" \
    --benchmark_filter='(BareCast|RawCast|FieldEval)/width:160/threads:1/' \
    --benchmark_min_time=0.5 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
done
echo "scenes in $work"
