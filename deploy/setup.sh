#!/usr/bin/env bash
# Installs what the project needs on Debian 12 (idempotent; quiet when all is there),
# then configures and builds one CMake preset.
#   deploy/setup.sh [PRESET]      PRESET: default (the default), ci, asan, cores
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  gnuplot-nox iproute2 util-linux procps
  libzstd-dev liblz4-dev libwebsocketpp-dev libboost-dev nlohmann-json3-dev nodejs
  clang libclang-rt-14-dev
  clang-format clang-tidy
  linux-perf
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm for the recording's independent-reader tests (docs/recording.md): Debian's npm on a fresh
# machine; a nodejs that ships its own npm (and conflicts with Debian's package) is kept as is.
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

preset="${1:-default}"
# Configure when the build dir is new, or when the presets changed since its cache was
# written (a preset's cacheVariables only reach the cache through `cmake --preset`). A
# changed CMakeLists.txt or CMakeCache.txt is picked up by the build itself (Ninja's
# re-run rule).
cache="build/${preset}/CMakeCache.txt"
if [[ ! -f "build/${preset}/build.ninja" || ! -f "$cache" || CMakePresets.json -nt "$cache" ]] ||
  [[ -f CMakeUserPresets.json && CMakeUserPresets.json -nt "$cache" ]]; then
  echo "setup: configuring preset $preset"
  cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset"
