add_library(antiswing_mixer_core STATIC src/mixer.cpp src/arming.cpp)
add_library(antiswing::mixer_core ALIAS antiswing_mixer_core)
target_include_directories(antiswing_mixer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_mixer_core PUBLIC antiswing::math PRIVATE fmt::fmt)
antiswing_target_defaults(antiswing_mixer_core)

antiswing_add_gtest(antiswing_mixer_core_test SOURCES test/mixer_test.cpp test/arming_test.cpp
  LIBS antiswing::mixer_core)
