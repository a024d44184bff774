# Lint as CTest tests (label lint), so `deploy/test.sh` runs them: clang-format (style of
# .clang-format) and clang-tidy (checks of .clang-tidy, with this build's
# compile_commands.json) over ANTISWING_LINT_DIRS. The list holds the directories that are
# clean today; widen it as directories are formatted (`deploy/lint.sh fix DIR`). clang-tidy
# over these takes about a minute on 2 cores; over the whole tree it would take much longer,
# which is why it runs on selected directories.
set(ANTISWING_LINT_DIRS "components/tools;components/common/config"
  CACHE STRING "directories (relative to the source root) checked by the lint tests")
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
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lint.sh tidy ${CMAKE_BINARY_DIR} ${ANTISWING_LINT_DIRS})
  set_tests_properties(lint_clang_tidy PROPERTIES LABELS lint TIMEOUT 600)
else()
  message(STATUS "clang-tidy not found: no lint_clang_tidy test (deploy/setup.sh installs it)")
endif()
