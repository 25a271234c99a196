#!/usr/bin/env bash
# Out-of-tree plugin test: install the SDK to a temporary prefix, build
# sdk/examples/constant_force against it with find_package(protoplan_sdk), run its conformance
# test (the SDK's soft-constraint suite from the installed protoplan/testing/ headers), load it
# with --plugin-dir and use it in a study.
#   out_of_tree.sh BUILD_DIR SOURCE_DIR BUILD_TYPE GENERATOR CXX_COMPILER
# The example is built with the build's own C++ compiler (under the asan preset, clang: a
# sanitized SDK links only with the runtimes of the compiler that built it).
set -euo pipefail
build=$1 src=$2 type=$3 gen=$4 cxx=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
test -f "$tmp/prefix/lib/cmake/protoplan_sdk/protoplan_sdkConfig.cmake"
cmake -S "$src/sdk/examples/constant_force" -B "$tmp/build" -G "$gen" \
      -DCMAKE_BUILD_TYPE="$type" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_CXX_COMPILER="$cxx" > "$tmp/configure.log"
cmake --build "$tmp/build" > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
test -f "$tmp/prefix/include/protoplan/testing/constraint_conformance.h"
# GoogleTest is a requirement of this test suite, so the example's test must have been built.
[ -x "$tmp/build/test_constant_force" ] || { echo "test_constant_force was not built (GoogleTest not found?)"; cat "$tmp/configure.log"; exit 1; }
"$tmp/build/test_constant_force" > "$tmp/test.log" 2>&1 || { echo "test_constant_force failed:"; cat "$tmp/test.log"; exit 1; }
grep -q "PASSED" "$tmp/test.log"
plugins=$("$build/bin/protoplan" plugins --json --plugin-dir "$tmp/build")
echo "$plugins" | grep -q '"name": "constant_force"' || { echo "constant_force not listed:"; echo "$plugins"; exit 1; }
echo "$plugins" | grep -q '"rejected": \[\]' || { echo "unexpected rejections:"; echo "$plugins"; exit 1; }
set +e
"$build/bin/protoplan" run "$src/tests/data/studies/peg_constant_force.json" --out "$tmp/out" \
    --plugin-dir "$tmp/build" --quiet
rc=$?
set -e
[ "$rc" -eq 0 ] || { echo "run exited with $rc"; cat "$tmp/out/run.log"; exit 1; }
grep -q '"name": "constant_force"' "$tmp/out/metrics.json"
grep -q "example_constant_force.so" "$tmp/out/metrics.json"
grep -q '"version": "1.2.0"' "$tmp/out/metrics.json"
echo "out-of-tree plugin built against the installed SDK, loaded and used: ok"
