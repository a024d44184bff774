# antiswing::runtime_cli: the part of the runtime without DDS (common flags, exit code 2 on
# bad input, spdlog setup, the shutdown flag): every node and the antiswing tool, also in
# the cores preset.
add_library(antiswing_runtime_cli STATIC src/node_args.cpp src/shutdown.cpp src/lock_memory.cpp src/filesystem.cpp)
add_library(antiswing::runtime_cli ALIAS antiswing_runtime_cli)
target_include_directories(antiswing_runtime_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_runtime_cli PUBLIC antiswing::config CLI11::CLI11 spdlog::spdlog)
antiswing_target_defaults(antiswing_runtime_cli)

if(ANTISWING_WITH_DDS)
# antiswing::runtime: what every node shares: common flags (--config, --domain, --log-level),
# config loading with exit code 2 on bad input, Clock, FixedRateLoop with statistics, clean
# shutdown on SIGINT/SIGTERM, the component/status heartbeat. See docs/runtime.md.
# antiswing::runtime_core: everything but the heartbeat, with no DDS vendor on its link line
# (the Cyclone DDS safety monitor uses it without pulling in the Fast DDS bus).
add_library(antiswing_runtime_core STATIC src/clock.cpp src/loop.cpp)
add_library(antiswing::runtime_core ALIAS antiswing_runtime_core)
target_include_directories(antiswing_runtime_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_runtime_core PUBLIC antiswing::runtime_cli antiswing::config CLI11::CLI11 spdlog::spdlog)
antiswing_target_defaults(antiswing_runtime_core)

add_library(antiswing_runtime STATIC src/heartbeat.cpp)
add_library(antiswing::runtime ALIAS antiswing_runtime)
target_link_libraries(antiswing_runtime PUBLIC antiswing::runtime_core antiswing::bus)
antiswing_target_defaults(antiswing_runtime)

antiswing_add_gtest(antiswing_runtime_test SOURCES test/runtime_test.cpp LIBS antiswing::runtime LABELS unit)

# The smallest node: used by the process-level tests in tests/integration/.
add_executable(antiswing_heartbeat example/heartbeat_main.cpp)
set_target_properties(antiswing_heartbeat PROPERTIES OUTPUT_NAME antiswing-heartbeat)
target_link_libraries(antiswing_heartbeat PRIVATE antiswing::runtime antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_heartbeat)
endif()
