add_library(antiswing_config STATIC src/yaml_loader.cpp src/doc_writer.cpp src/yaml_writer.cpp)
add_library(antiswing::config ALIAS antiswing_config)
target_include_directories(antiswing_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_config PUBLIC yaml-cpp fmt::fmt)
antiswing_target_defaults(antiswing_config)

antiswing_add_gtest(antiswing_config_test SOURCES test/config_test.cpp LIBS antiswing::config)
