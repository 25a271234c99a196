#!/usr/bin/env bash
# Out-of-tree plugin test: install the SDK to a temporary prefix, build
# sdk/examples/constant_force against it with find_package(protoplan_sdk), load it with
# --plugin-dir and use it in a study.
#   out_of_tree.sh BUILD_DIR SOURCE_DIR BUILD_TYPE GENERATOR
set -euo pipefail
build=$1 src=$2 type=$3 gen=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
test -f "$tmp/prefix/lib/cmake/protoplan_sdk/protoplan_sdkConfig.cmake"
cmake -S "$src/sdk/examples/constant_force" -B "$tmp/build" -G "$gen" \
      -DCMAKE_BUILD_TYPE="$type" -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/configure.log"
cmake --build "$tmp/build" > "$tmp/build.log"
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
