add_library(antiswing_launch_node STATIC src/supervisor.cpp src/arm_sequencer.cpp src/flight_report.cpp
  src/run_setup.cpp)
add_library(antiswing::launch_node ALIAS antiswing_launch_node)
target_include_directories(antiswing_launch_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_launch_node PUBLIC antiswing::launch_core antiswing::recording_core antiswing::config
  fmt::fmt)
antiswing_target_defaults(antiswing_launch_node)

add_executable(antiswing_launch src/main.cpp)
set_target_properties(antiswing_launch PROPERTIES OUTPUT_NAME antiswing-launch)
target_link_libraries(antiswing_launch PRIVATE antiswing::launch_node antiswing::bus_cyclone antiswing::runtime)
antiswing_target_defaults(antiswing_launch)

# Integration: the launcher over real processes (antiswing-heartbeat stands in for components).
antiswing_add_gtest(antiswing_launch_process_test SOURCES test/launch_process_test.cpp
  LIBS antiswing::test_support antiswing::launch_core LABELS integration)
target_compile_definitions(antiswing_launch_process_test PRIVATE
  LAUNCH_BIN="$<TARGET_FILE:antiswing_launch>" HEARTBEAT_BIN="$<TARGET_FILE:antiswing_heartbeat>")
add_dependencies(antiswing_launch_process_test antiswing_launch antiswing_heartbeat antiswing_record)

# The shipped simulation graph passes every check against the binaries this build made.
add_test(NAME launch_sim_graph_dry_run
  COMMAND $<TARGET_FILE:antiswing_launch> ${ANTISWING_SOURCE_DIR}/deploy/graphs/sim.yaml --dry-run
    --root ${ANTISWING_SOURCE_DIR})
set_tests_properties(launch_sim_graph_dry_run PROPERTIES LABELS functional
  PASS_REGULAR_EXPRESSION " 8\\. controller +antiswing-controller")  # 1. is the recorder of --record

# `antiswing launch ...` is antiswing-launch (components/tools/antiswing dispatches to it).
add_test(NAME antiswing_launch_subcommand_dry_run
  COMMAND $<TARGET_FILE:antiswing> launch ${ANTISWING_SOURCE_DIR}/deploy/graphs/sim.yaml --dry-run
    --root ${ANTISWING_SOURCE_DIR} --no-record)
set_tests_properties(antiswing_launch_subcommand_dry_run PROPERTIES LABELS functional
  PASS_REGULAR_EXPRESSION "1\\. safety_monitor +antiswing-safety-monitor")

# Unit: the arming sequence of --arm and the flight figures from a recording.
antiswing_add_gtest(antiswing_launch_node_test SOURCES test/arm_sequencer_test.cpp test/flight_report_test.cpp
  test/run_setup_test.cpp LIBS antiswing::launch_node LABELS unit)

# Integration: the whole flight stack launched over DDS (end to end, faults, restart, swap).
antiswing_add_gtest(antiswing_launch_flight_test SOURCES test/launch_flight_test.cpp
  LIBS antiswing::test_support antiswing::launch_node antiswing::bus_fastdds LABELS integration
  PROPERTIES RESOURCE_LOCK antiswing_flight_graph)  # one whole graph at a time on the 2 cores
target_compile_definitions(antiswing_launch_flight_test PRIVATE LAUNCH_BIN="$<TARGET_FILE:antiswing_launch>")
add_dependencies(antiswing_launch_flight_test antiswing antiswing_launch antiswing_record antiswing_simulator
  antiswing_mocap_bridge antiswing_swing_sensor antiswing_estimator antiswing_controller antiswing_mixer
  antiswing_safety_monitor)
