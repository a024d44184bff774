#!/usr/bin/env bash
# Builds the NatNet fuzz target with clang++ and runs it for a bounded number of inputs,
# starting from the committed corpus (test/corpus); new inputs go to the build directory.
#   run_fuzz.sh CLANGXX NATNET_SOURCE_DIR BUILD_DIR RUNS
# Exit 77 (CTest SKIP) when no clang++ with libFuzzer is available.
set -euo pipefail
cxx="$1" src="$2" build="$3" runs="$4"
if [[ -z "$cxx" || "$cxx" == *NOTFOUND* ]] || ! command -v "$cxx" >/dev/null; then
  echo "SKIP: no clang++ found, the libFuzzer target is not built"
  exit 77
fi
cmake -S "$src/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
cmake --build "$build" >/dev/null
mkdir -p "$build/new_inputs"
"$build/natnet_fuzz" -runs="$runs" -max_len=4096 -seed=1 "$build/new_inputs" "$src/test/corpus" 2>&1 | tail -n 3
