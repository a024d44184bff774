# antiswing-safety-monitor: the safety monitor process on Cyclone DDS (thin adapter around
# antiswing::safety_core). No Fast DDS library on its link line. See docs/safety.md.
add_library(antiswing_safety_monitor_node STATIC src/safety_monitor_node.cpp)
add_library(antiswing::safety_monitor_node ALIAS antiswing_safety_monitor_node)
target_include_directories(antiswing_safety_monitor_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_safety_monitor_node PUBLIC antiswing::safety_core antiswing::runtime_core)
antiswing_target_defaults(antiswing_safety_monitor_node)

add_library(antiswing_safety_monitor_cyclone STATIC src/cyclone_ports.cpp)
target_link_libraries(antiswing_safety_monitor_cyclone PUBLIC antiswing::safety_monitor_node antiswing::bus_cyclone)
antiswing_target_defaults(antiswing_safety_monitor_cyclone)

add_executable(antiswing_safety_monitor src/main.cpp)
set_target_properties(antiswing_safety_monitor PROPERTIES OUTPUT_NAME antiswing-safety-monitor)
target_link_libraries(antiswing_safety_monitor PRIVATE antiswing_safety_monitor_cyclone)
antiswing_target_defaults(antiswing_safety_monitor)

# Functional: the node driven through its ports, no DDS.
antiswing_add_gtest(antiswing_safety_monitor_node_test SOURCES test/safety_monitor_node_test.cpp
  LIBS antiswing::safety_monitor_node LABELS functional)

# Integration: the Cyclone process against Fast DDS publishers and subscribers on loopback.
antiswing_add_gtest(antiswing_safety_monitor_process_test SOURCES test/safety_monitor_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
target_compile_definitions(antiswing_safety_monitor_process_test PRIVATE
  SAFETY_MONITOR_BIN="$<TARGET_FILE:antiswing_safety_monitor>")
add_dependencies(antiswing_safety_monitor_process_test antiswing_safety_monitor)

# The monitor on any bus::Bus (the lockstep runner's in-memory bus): components/launch/lockstep.
add_library(antiswing_safety_monitor_bus STATIC src/bus_ports.cpp)
add_library(antiswing::safety_monitor_bus ALIAS antiswing_safety_monitor_bus)
target_link_libraries(antiswing_safety_monitor_bus PUBLIC antiswing::safety_monitor_node antiswing::bus)
antiswing_target_defaults(antiswing_safety_monitor_bus)
