# Swing sensor core: pot calibration, body-to-world step, swing angle/rate Kalman filter.
add_library(antiswing_swing_core STATIC src/calibration.cpp src/swing_filter.cpp)
add_library(antiswing::swing_core ALIAS antiswing_swing_core)
target_include_directories(antiswing_swing_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_swing_core PUBLIC antiswing::math antiswing::config)
antiswing_target_defaults(antiswing_swing_core)

antiswing_add_gtest(antiswing_swing_core_test SOURCES test/calibration_test.cpp test/swing_filter_test.cpp
  LIBS antiswing::swing_core antiswing::simulator_core)
