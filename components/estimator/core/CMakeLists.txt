# antiswing::estimator_core: the state estimator (docs/estimator.md). Eigen and the standard library only.
add_library(antiswing_estimator_core STATIC src/estimator.cpp)
add_library(antiswing::estimator_core ALIAS antiswing_estimator_core)
target_include_directories(antiswing_estimator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_estimator_core PUBLIC antiswing::math antiswing::config)
antiswing_target_defaults(antiswing_estimator_core)

# Unit tests: the filter alone, and on simulated flights (simulator core + a cascaded PD hold).
antiswing_add_gtest(antiswing_estimator_core_test
  SOURCES test/estimator_test.cpp test/estimator_flight_test.cpp
  LIBS antiswing::estimator_core antiswing::simulator_core antiswing::controller_core antiswing::mixer_core
  LABELS unit)

if(ANTISWING_BUILD_BENCHMARKS)
  add_executable(estimator_core_bench bench/estimator_core_bench.cpp)
  antiswing_target_defaults(estimator_core_bench)
  target_link_libraries(estimator_core_bench PRIVATE antiswing::estimator_core benchmark::benchmark benchmark::benchmark_main)
endif()
