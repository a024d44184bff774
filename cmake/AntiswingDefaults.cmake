# Project-wide compile settings, applied per target with antiswing_target_defaults().
add_library(antiswing_warnings INTERFACE)
target_compile_options(antiswing_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
if(ANTISWING_WERROR)
  target_compile_options(antiswing_warnings INTERFACE -Werror)
endif()

if(ANTISWING_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex, std::function)
  # when sanitizers are combined with optimisation; the default and ci builds keep the check.
  target_compile_options(antiswing_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# antiswing_target_defaults(<target>): warnings for the project's own code.
function(antiswing_target_defaults target)
  target_link_libraries(${target} PRIVATE antiswing_warnings)
endfunction()

# antiswing_add_gtest(<name> SOURCES ... LIBS ... [LABELS ...] [PROPERTIES <ctest property> <value> ...])
# One test executable, its tests discovered into CTest with the given labels.
function(antiswing_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  antiswing_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ANTISWING_SOURCE_DIR="${ANTISWING_SOURCE_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # Every test in a network namespace of its own (deploy/isolate-test.sh): the CTest runner
  # and the discovery step run the binary through it.
  set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR "${ANTISWING_SOURCE_DIR}/deploy/isolate-test.sh")
  # PROPERTIES: more CTest properties of every test of the binary (e.g. RESOURCE_LOCK name).
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
endfunction()
