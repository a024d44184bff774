# Lint as CTest tests (label lint), so `deploy/test.sh` runs them: clang-format (style of
# .clang-format) and clang-tidy (checks of .clang-tidy, with this build's
# compile_commands.json). clang-format covers ANTISWING_LINT_DIRS, the whole tree
# (components/ and tests/). clang-tidy runs one process per translation unit, two at a time,
# with a result cache (deploy/lint_tidy.py) for developers' repeated runs; a cold run costs
# about 20 s of CPU per unit (the checks walk every header's AST), 15-25 min over the whole
# tree on 2 cores, which a clean CI checkout (no cache) cannot afford. So the CTest test
# checks ANTISWING_TIDY_DIRS, a part of the tree that is clean and cheap enough; the whole tree
# is `deploy/lint.sh tidy build/default components tests` by hand (docs/build.md, "Lint").
set(ANTISWING_LINT_DIRS "components;tests"
  CACHE STRING "directories (relative to the source root) checked by the clang-format test")
set(ANTISWING_TIDY_DIRS "components/tools;components/common/config"
  CACHE STRING "directories (relative to the source root) checked by the clang-tidy test")
# A build directory configured before the lint covered the whole tree caches the old default.
if(ANTISWING_LINT_DIRS STREQUAL "components/tools;components/common/config")
  set_property(CACHE ANTISWING_LINT_DIRS PROPERTY VALUE "components;tests")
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
  set_tests_properties(lint_clang_tidy PROPERTIES LABELS lint TIMEOUT 1200)
  # The result cache: a second run of an unchanged unit is not run again; without the cache it is.
  add_test(NAME lint_clang_tidy_cache
    COMMAND bash -c "set -e; c=$(mktemp -d); trap 'rm -rf \"$c\"' EXIT; export ANTISWING_LINT_CACHE_DIR=$c;
      t() { '${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint.sh' tidy '${CMAKE_BINARY_DIR}' components/common/pwm/src/esc_curve.cpp; };
      o=$(t); grep -q '(0 unchanged since a clean run, 1 to run' <<< \"$o\";
      o=$(t); grep -q '(1 unchanged since a clean run, 0 to run' <<< \"$o\";
      o=$(ANTISWING_LINT_CACHE=0 t); grep -q '(0 unchanged since a clean run, 1 to run' <<< \"$o\"; echo ok")
  set_tests_properties(lint_clang_tidy_cache PROPERTIES LABELS lint)
else()
  message(STATUS "clang-tidy not found: no lint_clang_tidy test (deploy/setup.sh installs it)")
endif()
