#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds tests/package against it and
# runs it on a bundled world. Arguments: build dir, source dir.
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/package" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" >/dev/null
out=$("$tmp/consumer/consumer" "$src/data/worlds/corridor.yaml")
echo "$out"
[ "$out" = "4 objects" ]
