#!/usr/bin/env bash
# Lint of the C++ sources (CTest tests lint_clang_format and lint_clang_tidy, label lint).
#   deploy/lint.sh format DIR...            clang-format --dry-run --Werror (style: .clang-format)
#   deploy/lint.sh tidy BUILD_DIR DIR...    clang-tidy (checks: .clang-tidy) with BUILD_DIR's
#                                           compile_commands.json, on the .cpp files of DIR...
#   deploy/lint.sh fix DIR...               clang-format -i (rewrite in place)
# DIRs are relative to the repository root. Which DIRs the tests check is the CMake cache
# variable ANTISWING_LINT_DIRS (cmake/Lint.cmake). Exits non-zero on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
shift || true
sources() { find "$@" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.inc' \) | LC_ALL=C sort; }
case "$mode" in
  format)
    mapfile -t files < <(sources "$@")
    echo "lint: clang-format on ${#files[@]} files"
    clang-format --dry-run --Werror "${files[@]}"
    ;;
  fix)
    mapfile -t files < <(sources "$@")
    clang-format -i "${files[@]}"
    ;;
  tidy)
    build="$1"
    shift
    [[ -f "$build/compile_commands.json" ]] || { echo "lint: no $build/compile_commands.json" >&2; exit 2; }
    mapfile -t files < <(sources "$@" | grep '\.cpp$')
    echo "lint: clang-tidy on ${#files[@]} files"
    # -j2 by hand: two clang-tidy processes at a time.
    log=$(mktemp)
    rc=0
    printf '%s\n' "${files[@]}" | xargs -P 2 -n 4 clang-tidy -p "$build" --quiet --warnings-as-errors='*' > "$log" 2>&1 ||
      rc=$?
    grep -v '^[0-9]* warnings\? \(and [0-9]* errors\? \)\?generated\.$' "$log" || true
    rm -f "$log"
    exit "$rc"
    ;;
  *)
    sed -n '2,8p' "$0"
    exit 2
    ;;
esac
