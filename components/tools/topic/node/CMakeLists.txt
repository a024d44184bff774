add_library(antiswing_topic_node STATIC src/observer.cpp)
add_library(antiswing::topic_node ALIAS antiswing_topic_node)
target_include_directories(antiswing_topic_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_topic_node PUBLIC antiswing::topic_core antiswing::recording_node antiswing::bus_cyclone
  antiswing::config)
antiswing_target_defaults(antiswing_topic_node)

add_executable(antiswing_topic src/main.cpp)
set_target_properties(antiswing_topic PROPERTIES OUTPUT_NAME antiswing-topic)
target_link_libraries(antiswing_topic PRIVATE antiswing::topic_node antiswing::runtime fmt::fmt spdlog::spdlog)
antiswing_target_defaults(antiswing_topic)

# Fast DDS peer with predictable values (vehicle/state, safety/status, an emulated mixer).
add_executable(antiswing_topic_test_peer test/topic_test_peer.cpp)
target_link_libraries(antiswing_topic_test_peer PRIVATE antiswing::bus_fastdds antiswing::runtime)
antiswing_target_defaults(antiswing_topic_test_peer)

# Integration: antiswing-topic (Cyclone) against the Fast DDS peer on loopback.
antiswing_add_gtest(antiswing_topic_process_test SOURCES test/topic_process_test.cpp
  LIBS antiswing::test_support nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(antiswing_topic_process_test PRIVATE TOPIC_BIN="$<TARGET_FILE:antiswing_topic>"
  PEER_BIN="$<TARGET_FILE:antiswing_topic_test_peer>" TOOL_BIN="$<TARGET_FILE:antiswing>")
add_dependencies(antiswing_topic_process_test antiswing_topic antiswing_topic_test_peer antiswing)
