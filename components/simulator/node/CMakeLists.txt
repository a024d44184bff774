# antiswing-simulator: the node around antiswing::simulator_core (docs/simulator.md).
add_library(antiswing_simulator_node STATIC src/simulator_node.cpp src/udp_sink.cpp)
target_include_directories(antiswing_simulator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(antiswing_simulator_node PUBLIC antiswing::simulator_core antiswing::natnet antiswing::runtime
  antiswing::bus antiswing::udp)
antiswing_target_defaults(antiswing_simulator_node)

add_executable(antiswing_simulator src/main.cpp)
set_target_properties(antiswing_simulator PROPERTIES OUTPUT_NAME antiswing-simulator)
target_link_libraries(antiswing_simulator PRIVATE antiswing_simulator_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_simulator)

antiswing_add_gtest(antiswing_simulator_node_test SOURCES test/simulator_node_test.cpp
  LIBS antiswing_simulator_node LABELS functional)

antiswing_add_gtest(antiswing_simulator_process_test SOURCES test/simulator_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds antiswing::natnet LABELS integration)
target_compile_definitions(antiswing_simulator_process_test PRIVATE
  SIMULATOR_BIN="$<TARGET_FILE:antiswing_simulator>")
add_dependencies(antiswing_simulator_process_test antiswing_simulator)
