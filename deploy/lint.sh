#!/usr/bin/env bash
# Lint of the C++ sources (CTest tests lint_clang_format and lint_clang_tidy, label lint).
#   deploy/lint.sh format DIR...            clang-format --dry-run --Werror (style: .clang-format)
#   deploy/lint.sh tidy BUILD_DIR DIR...    clang-tidy (checks: .clang-tidy) with BUILD_DIR's
#                                           compile_commands.json, on its translation units in
#                                           DIR... (units whose key is in deploy/tidy_ledger.txt
#                                           or in the user cache are skipped)
#   deploy/lint.sh tidy-ledger BUILD_DIR [DIR...]
#                                           the same, then rewrite deploy/tidy_ledger.txt with the
#                                           keys of the clean units (DIR: components tests)
#   deploy/lint.sh tidy-keys BUILD_DIR [DIR...]  print every unit's key, run nothing
#   deploy/lint.sh fix DIR...               clang-format -i (rewrite in place)
# DIRs are relative to the repository root. Which DIRs the tests check are the CMake cache
# variables ANTISWING_LINT_DIRS and ANTISWING_TIDY_DIRS (cmake/Lint.cmake). Exits non-zero on any finding.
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
  tidy-ledger | tidy-keys)
    build="${1:?usage: deploy/lint.sh $mode BUILD_DIR [DIR...]}"
    shift
    [ $# -gt 0 ] || set -- components tests
    exec python3 deploy/lint_tidy.py "--${mode#tidy-}" "$build" "$@"
    ;;
  *)
    sed -n '2,14p' "$0"
    exit 2
    ;;
esac
