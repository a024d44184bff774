# Lint as CTest tests (label lint), so `deploy/test.sh` runs them: clang-format (style of
# .clang-format) and clang-tidy (checks of .clang-tidy, with this build's
# compile_commands.json), both over the whole tree (components/ and tests/). clang-tidy runs one
# process per translation unit, two at a time; a cold run costs about 20 s of CPU per unit (the
# checks walk every header's AST), far too long for a clean CI checkout. So a unit is not run
# when its key (a hash of everything that can change its result: deploy/lint_tidy.py) is in the
# committed ledger deploy/tidy_ledger.txt (refreshed with `deploy/lint.sh tidy-ledger
# build/default`, docs/build.md "Lint") or in the user's result cache: CI checks only the units
# changed since the ledger was written. A stale ledger costs time (hence the long timeout),
# never a finding.
set(ANTISWING_LINT_DIRS "components;tests"
  CACHE STRING "directories (relative to the source root) checked by the clang-format test")
set(ANTISWING_TIDY_DIRS "components;tests"
  CACHE STRING "directories (relative to the source root) checked by the clang-tidy test")
# A build directory configured before the lint covered the whole tree caches the old default.
if(ANTISWING_LINT_DIRS STREQUAL "components/tools;components/common/config")
  set_property(CACHE ANTISWING_LINT_DIRS PROPERTY VALUE "components;tests")
endif()
if(ANTISWING_TIDY_DIRS STREQUAL "components/tools;components/common/config")
  set_property(CACHE ANTISWING_TIDY_DIRS PROPERTY VALUE "components;tests")
endif()
find_program(ANTISWING_CLANG_FORMAT clang-format)
find_program(ANTISWING_CLANG_TIDY clang-tidy)
if(ANTISWING_CLANG_FORMAT)
  add_test(NAME lint_clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint.sh format ${ANTISWING_LINT_DIRS})
  set_tests_properties(lint_clang_format PROPERTIES LABELS lint)
else()
  message(STATUS "clang-format not found: no lint_clang_format test (deploy/setup.sh installs it)")
endif()
if(ANTISWING_CLANG_TIDY)
  add_test(NAME lint_clang_tidy
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint.sh tidy ${CMAKE_BINARY_DIR} ${ANTISWING_TIDY_DIRS})
  set_tests_properties(lint_clang_tidy PROPERTIES LABELS lint TIMEOUT 3600)
  # The result cache (without the ledger): a second run of an unchanged unit is not run again;
  # without the cache it is.
  add_test(NAME lint_clang_tidy_cache
    COMMAND bash -c "set -e; c=$(mktemp -d); trap 'rm -rf \"$c\"' EXIT; export ANTISWING_LINT_CACHE_DIR=$c ANTISWING_LINT_LEDGER=;
      t() { '${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint.sh' tidy '${CMAKE_BINARY_DIR}' components/common/pwm/src/esc_curve.cpp; };
      o=$(t); grep -q '0 skipped by the ledger, 0 skipped by the cache, 1 to run' <<< \"$o\";
      o=$(t); grep -q '0 skipped by the ledger, 1 skipped by the cache, 0 to run' <<< \"$o\";
      o=$(ANTISWING_LINT_CACHE=0 t); grep -q '0 skipped by the ledger, 0 skipped by the cache, 1 to run' <<< \"$o\"; echo ok")
  set_tests_properties(lint_clang_tidy_cache PROPERTIES LABELS lint)
  # The ledger on a temporary copy: a clean unit is skipped (also in another checkout with the ci
  # flags), a unit whose header or define changed is checked again and its finding reported.
  add_test(NAME lint_tidy_ledger COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint_tidy_test.py LedgerTest)
  set_tests_properties(lint_tidy_ledger PROPERTIES LABELS lint)
else()
  message(STATUS "clang-tidy not found: no lint_clang_tidy test (deploy/setup.sh installs it)")
endif()
# The key: the same for the presets' and checkouts' differences (-g, warning flags, -O level,
# paths), different for a header's content, a define, the configuration (no clang-tidy needed).
add_test(NAME lint_tidy_key COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint_tidy_test.py KeyTest)
set_tests_properties(lint_tidy_key PROPERTIES LABELS lint)
