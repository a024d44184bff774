#!/usr/bin/env bash
# The project's test command: installs what is missing, builds, runs the whole suite
# through CTest. Exits non-zero on any failure.
#   deploy/test.sh [PRESET] [--] [extra ctest args]     e.g. deploy/test.sh -- -L unit
# PRESET is a test preset of CMakePresets.json (default, ci, asan, asan-unit, cores); an argument that
# starts with '-' is not a preset: it and everything after it go to CTest.
# In CI (CI=true) the preset defaults to `ci` (warnings are errors).
# DDS tests must not send a packet off this machine, and concurrent runs must not see each
# other: the suite runs inside a private network namespace (only loopback) with a private
# mount namespace whose /dev/shm is a fresh tmpfs (Fast DDS shared memory, Cyclone's
# iceoryx), where the machine allows it; with fewer permissions it falls back step by step.
set -euo pipefail
cd "$(dirname "$0")/.."

default_preset=default
if [[ "${CI:-}" == "true" ]]; then default_preset=ci; fi
preset="$default_preset"
if [[ $# -gt 0 && "$1" != -* ]]; then
  preset="$1"
  shift
fi
if [[ "${1:-}" == "--" ]]; then shift; fi

ctest_cmd=(ctest --preset "$preset" "$@")
if [[ "${ANTISWING_TEST_DRY_RUN:-}" == 1 ]]; then  # tests/CMakeLists.txt: test_sh_arguments
  echo "${ctest_cmd[*]}"
  exit 0
fi

./deploy/setup.sh "$preset"
if unshare -n -m --propagation private bash -c 'mount -t tmpfs none /dev/shm' 2>/dev/null; then
  echo "test: running the suite in a private network namespace (loopback only) with a private /dev/shm"
  exec unshare -n -m --propagation private \
    bash -c 'mount -t tmpfs none /dev/shm && ip link set lo up && exec "$@"' _ "${ctest_cmd[@]}"
elif unshare -n true 2>/dev/null; then
  echo "test: running the suite in a private network namespace (loopback only); /dev/shm is shared (no mount namespace here)"
  exec unshare -n bash -c 'ip link set lo up && exec "$@"' _ "${ctest_cmd[@]}"
else
  echo "test: no network namespaces here; running on plain loopback"
  exec "${ctest_cmd[@]}"
fi
