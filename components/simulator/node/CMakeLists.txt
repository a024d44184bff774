# antiswing-simulator: the node around antiswing::simulator_core (docs/simulator.md).
add_library(antiswing_simulator_node STATIC src/simulator_node.cpp src/udp_sink.cpp src/swing_fifo.cpp
  src/pwm_rotor_input.cpp)
target_include_directories(antiswing_simulator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(antiswing_simulator_node PUBLIC antiswing::simulator_core antiswing::natnet antiswing::pwm
  antiswing::runtime antiswing::bus antiswing::evdev antiswing::udp)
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

# The pot as an input_event stream into a FIFO (swing_fifo.path).
antiswing_add_gtest(antiswing_simulator_swing_fifo_test SOURCES test/swing_fifo_test.cpp
  LIBS antiswing_simulator_node LABELS functional)
# The PWM rotor input (docs/mixer.md, "PWM in simulation").
antiswing_add_gtest(antiswing_simulator_pwm_input_test SOURCES test/pwm_rotor_input_test.cpp
  LIBS antiswing_simulator_node LABELS functional)
