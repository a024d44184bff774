add_library(antiswing_controller_core STATIC
  src/cascade.cpp
  src/anti_swing.cpp
  src/cable_estimate.cpp
  src/attitude_pd.cpp
  src/adaptive_baseline.cpp
  src/pid.cpp
  src/lqr.cpp
  src/factory.cpp
  src/flight_rules.cpp)
add_library(antiswing::controller_core ALIAS antiswing_controller_core)
target_include_directories(antiswing_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_controller_core PUBLIC antiswing::math antiswing::config)
antiswing_target_defaults(antiswing_controller_core)

antiswing_add_gtest(antiswing_controller_core_test
  SOURCES test/anti_swing_test.cpp test/cable_estimate_test.cpp test/cascade_test.cpp test/baselines_test.cpp test/lqr_test.cpp
  test/flight_rules_test.cpp
  LIBS antiswing::controller_core)

antiswing_add_gtest(antiswing_controller_hover_test
  SOURCES test/hover_closed_loop_test.cpp
  LIBS antiswing::controller_core antiswing::simulator_core antiswing::mixer_core antiswing::config
  LABELS functional)
