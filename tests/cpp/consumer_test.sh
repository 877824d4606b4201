#!/usr/bin/env bash
# Installs the built library into a scratch prefix, then configures, builds and runs the consumer
# project in examples/cpp against it with find_package(bevplan).
set -euo pipefail
cmake=$1 build_dir=$2 example_dir=$3 work=$4
rm -rf "$work"
"$cmake" --install "$build_dir" --prefix "$work/prefix" --component cpp >/dev/null
"$cmake" -S "$example_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
"$cmake" --build "$work/build" -j 2 >/dev/null
"$work/build/bevplan_example"
