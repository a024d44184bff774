# Test infrastructure and multi-process integration tests over DDS on loopback.
# Tiers (CTest labels): unit (cores, libraries), functional (a node or library against the
# FakeBus or one in-process DDS participant), integration (several processes over DDS).
#
# tests/support: antiswing::test_support (ChildProcess, RAII child processes) for everybody's
# integration tests: link it and #include "child_process.hpp".
add_library(antiswing_test_support STATIC support/child_process.cpp)
add_library(antiswing::test_support ALIAS antiswing_test_support)
target_include_directories(antiswing_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
antiswing_target_defaults(antiswing_test_support)

antiswing_add_gtest(antiswing_child_process_test SOURCES support/child_process_test.cpp
  LIBS antiswing::test_support LABELS unit)

if(ANTISWING_WITH_DDS)
  # The two interop processes: one per vendor, each writes or reads every IDL type.
  add_executable(antiswing_interop_fastdds integration/interop_fastdds.cpp)
  target_link_libraries(antiswing_interop_fastdds PRIVATE antiswing::bus_fastdds)
  antiswing_target_defaults(antiswing_interop_fastdds)
  add_executable(antiswing_interop_cyclone integration/interop_cyclone.cpp)
  target_link_libraries(antiswing_interop_cyclone PRIVATE antiswing::bus_cyclone)
  antiswing_target_defaults(antiswing_interop_cyclone)

  antiswing_add_gtest(antiswing_interop_test SOURCES integration/interop_test.cpp
    LIBS antiswing::test_support LABELS integration)
  target_compile_definitions(antiswing_interop_test PRIVATE
    INTEROP_FASTDDS_BIN="$<TARGET_FILE:antiswing_interop_fastdds>"
    INTEROP_CYCLONE_BIN="$<TARGET_FILE:antiswing_interop_cyclone>")
  add_dependencies(antiswing_interop_test antiswing_interop_fastdds antiswing_interop_cyclone)

  antiswing_add_gtest(antiswing_runtime_process_test SOURCES integration/runtime_process_test.cpp
    LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
  target_compile_definitions(antiswing_runtime_process_test PRIVATE
    HEARTBEAT_BIN="$<TARGET_FILE:antiswing_heartbeat>")
  add_dependencies(antiswing_runtime_process_test antiswing_heartbeat)

  antiswing_add_gtest(antiswing_loopback_test SOURCES integration/loopback_test.cpp
    LIBS antiswing::bus_fastdds antiswing::bus_cyclone antiswing_simulator_node antiswing::mocap_bridge_node
    LABELS integration)
endif()

if(ANTISWING_WITH_DDS)
  # docs/config_reference.md is generated from the config schemas of every process and tool;
  # this test fails when the committed file and the code disagree.
  add_test(NAME config_reference_up_to_date
    COMMAND bash -c "'${ANTISWING_SOURCE_DIR}/deploy/gen-config-docs.sh' \"$0\" | diff -u '${ANTISWING_SOURCE_DIR}/docs/config_reference.md' - && echo 'docs/config_reference.md is up to date' || { echo 'docs/config_reference.md is stale: run deploy/gen-config-docs.sh build/default/bin > docs/config_reference.md'; exit 1; }"
      $<TARGET_FILE_DIR:antiswing>)
  set_tests_properties(config_reference_up_to_date PROPERTIES LABELS functional)
endif()

if(ANTISWING_WITH_DDS)
  # The swing sensor's evdev path in simulation: the simulator's pot FIFO -> antiswing-swing-sensor.
  antiswing_add_gtest(antiswing_swing_sim_fifo_test SOURCES integration/swing_sim_fifo_test.cpp
    LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
  target_compile_definitions(antiswing_swing_sim_fifo_test PRIVATE
    SIMULATOR_BIN="$<TARGET_FILE:antiswing_simulator>" SWING_SENSOR_BIN="$<TARGET_FILE:antiswing_swing_sensor>")
  add_dependencies(antiswing_swing_sim_fifo_test antiswing_simulator antiswing_swing_sensor)
  # The Fast DDS mixer obeys the Cyclone DDS safety monitor; violation-to-motors latency.
  antiswing_add_gtest(antiswing_safety_mixer_test SOURCES integration/safety_mixer_test.cpp
    LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
  target_compile_definitions(antiswing_safety_mixer_test PRIVATE
    SAFETY_MONITOR_BIN="$<TARGET_FILE:antiswing_safety_monitor>" MIXER_BIN="$<TARGET_FILE:antiswing_mixer>")
  add_dependencies(antiswing_safety_mixer_test antiswing_safety_monitor antiswing_mixer)
endif()
# deploy/test.sh: arguments after the preset (or after --, or starting with -) go to CTest.
add_test(NAME test_sh_arguments
  COMMAND bash -c "set -e; t='${ANTISWING_SOURCE_DIR}/deploy/test.sh'; export ANTISWING_TEST_DRY_RUN=1 CI=;
    test \"$($t -- -L unit)\" = 'ctest --preset default -L unit';
    test \"$($t -L unit -R x)\" = 'ctest --preset default -L unit -R x';
    test \"$($t cores -- -L unit)\" = 'ctest --preset cores -L unit';
    test \"$($t cores)\" = 'ctest --preset cores';
    test \"$($t asan-unit)\" = 'ctest --preset asan-unit';
    test \"$(CI=true $t)\" = 'ctest --preset ci'; echo ok")
set_tests_properties(test_sh_arguments PROPERTIES LABELS unit)

if(ANTISWING_WITH_DDS)
  # The vehicle and hil graphs pass the launcher's checks against this build's binaries
  # (vehicle.yaml: no device is opened by --dry-run).
  add_test(NAME launch_vehicle_graph_dry_run
    COMMAND $<TARGET_FILE:antiswing_launch> ${ANTISWING_SOURCE_DIR}/deploy/graphs/vehicle.yaml --dry-run
      --root ${ANTISWING_SOURCE_DIR})
  add_test(NAME launch_hil_graph_dry_run
    COMMAND $<TARGET_FILE:antiswing_launch> ${ANTISWING_SOURCE_DIR}/deploy/graphs/hil.yaml --dry-run
      --root ${ANTISWING_SOURCE_DIR})
  set_tests_properties(launch_vehicle_graph_dry_run launch_hil_graph_dry_run PROPERTIES LABELS functional
    PASS_REGULAR_EXPRESSION " 8\\. controller +antiswing-controller")  # 1. is the recorder of --record
endif()
