#!/usr/bin/env bash
# Lint of the C++ sources (CTest tests lint_clang_format and lint_clang_tidy, label lint).
#   deploy/lint.sh format DIR...            clang-format --dry-run --Werror (style: .clang-format)
#   deploy/lint.sh tidy BUILD_DIR DIR...    clang-tidy (checks: .clang-tidy) with BUILD_DIR's
#                                           compile_commands.json, on its translation units in
#                                           DIR... (unchanged passing units are cached)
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
    # One clang-tidy process per translation unit, ANTISWING_LINT_JOBS (2) at a time, with a
    # result cache shared by the checkouts of the machine: deploy/lint_tidy.py.
    exec python3 deploy/lint_tidy.py "$@"
    ;;
  *)
    sed -n '2,8p' "$0"
    exit 2
    ;;
esac
