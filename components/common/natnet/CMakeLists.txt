# NatNet codec shared by the simulator's emitter/server and the mocap bridge (docs/natnet.md).
add_library(antiswing_natnet STATIC src/natnet.cpp)
add_library(antiswing::natnet ALIAS antiswing_natnet)
target_include_directories(antiswing_natnet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_natnet PUBLIC Eigen3::Eigen)
antiswing_target_defaults(antiswing_natnet)

antiswing_add_gtest(antiswing_natnet_test SOURCES test/natnet_test.cpp LIBS antiswing::natnet LABELS unit)
antiswing_add_gtest(antiswing_natnet_versions_test SOURCES test/natnet_versions_test.cpp LIBS antiswing::natnet
  LABELS unit)
target_compile_definitions(antiswing_natnet_versions_test PRIVATE
  NATNET_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/corpus")

# libFuzzer target, built with clang++ in a separate small CMake project (fuzz/) and run for a
# bounded number of inputs from the committed corpus. Skipped (CTest SKIP) without clang++.
find_program(ANTISWING_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
add_test(NAME natnet_fuzz
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh "${ANTISWING_CLANGXX}" ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20000)
set_tests_properties(natnet_fuzz PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)
