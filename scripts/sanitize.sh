#!/usr/bin/env bash
# The sanitizer builds of CI (.ci/run, after scripts/test.sh):
#   1. ASan + UBSan (GF_SANITIZE=address,undefined) in build-asan/: the whole
#      ctest suite but its slowest test (see below), then the batch command on
#      the bathhouse.
#   2. TSan (GF_SANITIZE=thread) in build-tsan/: the tests that evaluate in
#      parallel (multi-threaded Phi, slices, caches, stores, comparisons),
#      then the batch command.
# Both are lean: -O1 -g1 (line tables for the reports), no benchmarks, no
# examples, only the test programs and the tool (no header checks).
# tests/sanitizers/: the suppressions (each with its reason) and the shim
# that lets TSan see the synchronisation inside Debian's uninstrumented TBB.
#   bash scripts/sanitize.sh [asan|tsan|all]      (default: all)
# GF_ASAN_BUILD_DIR / GF_TSAN_BUILD_DIR build elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
what="${1:-all}"
asan_dir="${GF_ASAN_BUILD_DIR:-build-asan}"
tsan_dir="${GF_TSAN_BUILD_DIR:-build-tsan}"
jobs="$(nproc)"
# A failing run does not stop the next one; the script fails at the end.
failed=()
# Each phase's wall time, for the CI log.
started=$SECONDS
took() { echo "== $1 took $((SECONDS - started)) s"; started=$SECONDS; }
# Release with NDEBUG, as the suite is written for, but -O1 -g1.
common=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG"
        -DGF_WERROR=ON -DGF_BUILD_BENCH=OFF -DGF_BUILD_EXAMPLES=OFF)

# The CLI's batch command, which no ctest test runs to the end: a scene, then
# a few random walks evaluated in parallel.
batch_smoke() {
  local bin="$1/bin/guidefield" tmp
  tmp="$(mktemp -d)"
  "$bin" scene bathhouse --out "$tmp/scene" > /dev/null
  "$bin" batch --scene "$tmp/scene/scene.json" --walks 2 --threads 2 --dt 0.05 --out "$tmp/batch" > /dev/null
  rm -rf "$tmp"
}

if [ "$what" = all ] || [ "$what" = asan ]; then
  echo "== ASan + UBSan: build ($asan_dir)"
  cmake -S . -B "$asan_dir" "${common[@]}" -DGF_SANITIZE=address,undefined > /dev/null
  # The test programs and what they need (the libraries, the tool), not the
  # header checks: they are compiled, never run.
  cmake --build "$asan_dir" -j"$jobs" --target guidefield_lib_tests guidefield_planner_tests guidefield_app_tests
  took "ASan + UBSan build"
  echo "== ASan + UBSan: the whole suite but one"
  # Through the environment, so that they reach bin/guidefield as the app
  # tests run it through the shell, and the installed package's programs.
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
  # All but Cli.CompareWritesEveryScenarioAndMethod: 3 min under ASan (the
  # bound solved from every start on 1/30 s knots), a tenth of CI's time.
  # The code it runs is RunComparison's and the bound's, which Comparison.*
  # and OfflineBound.* run under ASan here; the Release suite runs it whole.
  ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs" -E '^Cli\.CompareWritesEveryScenarioAndMethod$' ||
    failed+=("ASan + UBSan tests")
  batch_smoke "$asan_dir" || failed+=("ASan + UBSan batch")
  took "ASan + UBSan tests"
  unset ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS
fi

if [ "$what" = all ] || [ "$what" = tsan ]; then
  echo "== TSan: build ($tsan_dir)"
  cmake -S . -B "$tsan_dir" "${common[@]}" -DGF_SANITIZE=thread > /dev/null
  cmake --build "$tsan_dir" -j"$jobs" --target guidefield_lib_tests guidefield_planner_tests guidefield_app_tests
  # TBB's synchronisation, made visible to TSan (see the file).
  shim="$(cd "$tsan_dir" && pwd)/libgf_tbb_tsan.so"
  c++ -std=c++17 -shared -fPIC -O1 -Wall -Wextra -Werror tests/sanitizers/tbb_tsan.cpp -o "$shim"
  took "TSan build"
  echo "== TSan: the tests that evaluate in parallel"
  # Multi-threaded Phi and gradients, slices, casting, the caches and the
  # store under concurrent use, progress from many threads, RunComparison's
  # parallel walks (planner tests) and eval --threads through the tool; the
  # batch command below. (Not Cli.CompareWritesEveryScenarioAndMethod: 1.5 min
  # in Release, far too slow under TSan for what Comparison.* already covers.)
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizers/tsan.supp"
  export INTEL_LIBITTNOTIFY64="$shim" INTEL_ITTNOTIFY_GROUPS=sync LD_PRELOAD="$shim"
  parallel_tests='^((FieldThreads|ComputeSlice|CacheConcurrency|FieldStoreTest|ProgressReporter|ProgressTest|Comparison|WalkComparison)\.|FieldGradient\.BitIdenticalForAnyThreadCount|LocalSurrogate\.Concurrent|SurfaceTexture\.Deterministic|RaycasterCastView\.AnyTileRowSplit|Cli\.EvalThreadsDoNotChangeTheResult)'
  # TSan needs its fixed shadow memory layout, which the kernel's address
  # randomisation can break ("unexpected memory mapping" where
  # vm.mmap_rnd_bits > 28): the run goes without it where setarch can.
  norandom=()
  if setarch "$(uname -m)" -R true 2> /dev/null; then norandom=(setarch "$(uname -m)" -R); fi
  "${norandom[@]}" ctest --test-dir "$tsan_dir" --output-on-failure -j"$jobs" -R "$parallel_tests" ||
    failed+=("TSan tests")
  "${norandom[@]}" bash -c "$(declare -f batch_smoke); batch_smoke '$tsan_dir'" || failed+=("TSan batch")
  took "TSan tests"
  unset TSAN_OPTIONS INTEL_LIBITTNOTIFY64 INTEL_ITTNOTIFY_GROUPS LD_PRELOAD
fi

if [ ${#failed[@]} -gt 0 ]; then
  printf 'sanitizers: failed: %s\n' "${failed[@]}" >&2
  exit 1
fi
