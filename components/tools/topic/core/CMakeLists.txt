find_package(nlohmann_json 3 REQUIRED)
add_library(antiswing_topic_core STATIC src/topic_core.cpp)
add_library(antiswing::topic_core ALIAS antiswing_topic_core)
target_include_directories(antiswing_topic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_topic_core PUBLIC antiswing::recording_core nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
antiswing_target_defaults(antiswing_topic_core)

antiswing_add_gtest(antiswing_topic_core_test SOURCES test/topic_core_test.cpp LIBS antiswing::topic_core LABELS unit)
