# antiswing-swing-sensor: the payload-swing sensor process (docs/swing_sensor.md).
add_library(antiswing_swing_node STATIC src/swing_sensor_node.cpp)
add_library(antiswing::swing_node ALIAS antiswing_swing_node)
target_include_directories(antiswing_swing_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_swing_node PUBLIC antiswing::swing_core antiswing::evdev antiswing::bus
  antiswing::runtime)
antiswing_target_defaults(antiswing_swing_node)

add_executable(antiswing_swing_sensor src/main.cpp)
set_target_properties(antiswing_swing_sensor PROPERTIES OUTPUT_NAME antiswing-swing-sensor)
target_link_libraries(antiswing_swing_sensor PRIVATE antiswing::swing_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_swing_sensor)

# Functional: the node on the FakeBus with the in-memory port and a FIFO.
antiswing_add_gtest(antiswing_swing_node_test SOURCES test/swing_sensor_node_test.cpp
  LIBS antiswing::swing_node antiswing::simulator_core LABELS functional)

# Integration: the process over Fast DDS on loopback.
antiswing_add_gtest(antiswing_swing_process_test SOURCES test/swing_sensor_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds antiswing::evdev antiswing::swing_core LABELS integration)
target_compile_definitions(antiswing_swing_process_test PRIVATE
  SWING_SENSOR_BIN="$<TARGET_FILE:antiswing_swing_sensor>")
add_dependencies(antiswing_swing_process_test antiswing_swing_sensor)
