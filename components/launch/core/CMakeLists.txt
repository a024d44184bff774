add_library(antiswing_launch_core STATIC src/graph.cpp)
add_library(antiswing::launch_core ALIAS antiswing_launch_core)
target_include_directories(antiswing_launch_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_launch_core PUBLIC antiswing::config)
antiswing_target_defaults(antiswing_launch_core)

antiswing_add_gtest(antiswing_launch_core_test SOURCES test/graph_test.cpp LIBS antiswing::launch_core)
