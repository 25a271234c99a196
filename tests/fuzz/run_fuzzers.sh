#!/usr/bin/env bash
# Runs every fuzz target of an `asan` build for a bounded time each, from fresh seed corpora:
#   run_fuzzers.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Exit 1 at the first target that finds a crash, a leak, undefined behaviour or a hang (its
# reproducer is left in BUILD_DIR/fuzz/<target>/artifacts/). CI runs it with 30 s per target.
set -euo pipefail
build=$(cd "$1" && pwd) seconds=$2
shift 2
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_study fuzz_trajectory fuzz_metrics fuzz_urdf fuzz_sdf fuzz_moveit fuzz_procedural fuzz_mesh)
work="$build/fuzz"
rm -rf "$work/seeds"
"$src/tests/fuzz/make_corpus.sh" "$src" "$work/seeds" > "$work.seeds.log" 2>&1 || { cat "$work.seeds.log"; exit 1; }
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$src/tests/sanitizers/lsan.supp:print_suppressions=0}"
export PROTOPLAN_CACHE_DIR="$work/cache"
# The targets write their inputs into a scratch folder under TMPDIR: keep it in the build.
export TMPDIR="$work/tmp"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
for t in "${targets[@]}"; do
  dir="$work/$t"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  log="$dir/run.log"
  # A unit running longer than this is a hang. fuzz_study's seeds are the shipped studies, whose
  # distance fields take up to 90 s to build under the sanitizers before they are cached (a
  # second in a release build).
  limit=20
  [ "$t" != fuzz_study ] || limit=180
  # A fixed seed (FUZZ_SEED, default 1): the same mutations in the same order on every run, so a
  # CI run explores what the last one did (as far as its time allows) and a failure reproduces.
  if ! "$build/bin/$t" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout="$limit" -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="$dir/artifacts/" "$dir/corpus" "$work/seeds/$t" > "$log" 2>&1; then
    echo "$t: FAILED (reproducer in $dir/artifacts/)"; tail -n 60 "$log"; exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  echo "$t: ${runs} executions in ${seconds} s, no crash"
done
