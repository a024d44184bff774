# antiswing-mocap-bridge: the NatNet client process around antiswing::mocap_bridge_core.
# See docs/mocap_bridge.md.
add_library(antiswing_mocap_bridge_node STATIC src/mocap_bridge_node.cpp src/udp_ports.cpp)
add_library(antiswing::mocap_bridge_node ALIAS antiswing_mocap_bridge_node)
target_include_directories(antiswing_mocap_bridge_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_mocap_bridge_node PUBLIC antiswing::mocap_bridge_core antiswing::udp antiswing::bus
  antiswing::runtime)
antiswing_target_defaults(antiswing_mocap_bridge_node)

add_executable(antiswing_mocap_bridge src/main.cpp)
set_target_properties(antiswing_mocap_bridge PROPERTIES OUTPUT_NAME antiswing-mocap-bridge)
target_link_libraries(antiswing_mocap_bridge PRIVATE antiswing::mocap_bridge_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_mocap_bridge)

# Functional: the node on the FakeBus with in-memory datagram ports.
antiswing_add_gtest(antiswing_mocap_bridge_node_test SOURCES test/mocap_bridge_node_test.cpp
  LIBS antiswing::mocap_bridge_node LABELS functional)

# Integration: the bridge process against the simulator process over loopback UDP and DDS.
antiswing_add_gtest(antiswing_mocap_bridge_process_test SOURCES test/mocap_bridge_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds antiswing::udp antiswing::natnet LABELS integration)
target_compile_definitions(antiswing_mocap_bridge_process_test PRIVATE
  BRIDGE_BIN="$<TARGET_FILE:antiswing_mocap_bridge>" SIMULATOR_BIN="$<TARGET_FILE:antiswing_simulator>"
  ANTISWING_REPO_DIR="${ANTISWING_SOURCE_DIR}")
add_dependencies(antiswing_mocap_bridge_process_test antiswing_mocap_bridge antiswing_simulator)
