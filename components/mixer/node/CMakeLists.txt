# antiswing-mixer: the mixer process (thin adapter around antiswing::mixer_core). See docs/mixer.md.
# The vehicle file is read through antiswing::vehicle's VehicleParams schema (the one schema of
# config/vehicle/*.yaml).
add_library(antiswing_mixer_node STATIC src/mixer_node.cpp)
add_library(antiswing::mixer_node ALIAS antiswing_mixer_node)
target_include_directories(antiswing_mixer_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_mixer_node PUBLIC antiswing::mixer_core antiswing::pwm antiswing::bus antiswing::runtime
  PUBLIC antiswing::vehicle)
antiswing_target_defaults(antiswing_mixer_node)

add_executable(antiswing_mixer src/main.cpp)
set_target_properties(antiswing_mixer PROPERTIES OUTPUT_NAME antiswing-mixer)
target_link_libraries(antiswing_mixer PRIVATE antiswing::mixer_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_mixer)

# Functional: the node on the FakeBus with an in-memory PWM port.
antiswing_add_gtest(antiswing_mixer_node_test SOURCES test/mixer_node_test.cpp
  LIBS antiswing::mixer_node LABELS functional)

# Integration: the process over Fast DDS on loopback.
antiswing_add_gtest(antiswing_mixer_process_test SOURCES test/mixer_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
target_compile_definitions(antiswing_mixer_process_test PRIVATE MIXER_BIN="$<TARGET_FILE:antiswing_mixer>")
add_dependencies(antiswing_mixer_process_test antiswing_mixer)
