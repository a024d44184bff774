add_library(antiswing_simulator_core STATIC
  src/plant.cpp
  src/disturbance.cpp
  src/sensors.cpp
  src/scenario.cpp
  src/simulation.cpp)
add_library(antiswing::simulator_core ALIAS antiswing_simulator_core)
target_include_directories(antiswing_simulator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_simulator_core PUBLIC antiswing::vehicle antiswing::math antiswing::config antiswing::pwm_curve)
antiswing_target_defaults(antiswing_simulator_core)

antiswing_add_gtest(antiswing_simulator_core_test
  SOURCES
    test/plant_test.cpp
    test/disturbance_test.cpp
    test/sensors_test.cpp
    test/simulation_test.cpp
    test/scenario_files_test.cpp
  LIBS antiswing::simulator_core
  LABELS unit)

if(ANTISWING_BUILD_BENCHMARKS)
  add_executable(simulator_core_bench bench/simulator_core_bench.cpp)
  antiswing_target_defaults(simulator_core_bench)
  target_link_libraries(simulator_core_bench PRIVATE antiswing::simulator_core benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(simulator_core_bench PRIVATE ANTISWING_SOURCE_DIR="${ANTISWING_SOURCE_DIR}")
endif()
