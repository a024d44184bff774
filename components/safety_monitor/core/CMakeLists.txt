# antiswing::safety_core: the safety monitor's rules engine (docs/safety.md). No DDS, no clock.
add_library(antiswing_safety_core STATIC src/config.cpp src/rules_engine.cpp)
add_library(antiswing::safety_core ALIAS antiswing_safety_core)
target_include_directories(antiswing_safety_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_safety_core PUBLIC antiswing::config fmt::fmt)
antiswing_target_defaults(antiswing_safety_core)

antiswing_add_gtest(antiswing_safety_core_test SOURCES test/rules_engine_test.cpp LIBS antiswing::safety_core)
