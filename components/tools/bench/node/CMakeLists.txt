# antiswing-bench: the Fast DDS ping-pong and the recording analysis of deploy/bench.sh.
add_library(antiswing_bench_node STATIC src/pingpong.cpp)
add_library(antiswing::bench_node ALIAS antiswing_bench_node)
target_include_directories(antiswing_bench_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_bench_node PUBLIC antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_bench_node)

add_executable(antiswing_bench src/main.cpp)
set_target_properties(antiswing_bench PROPERTIES OUTPUT_NAME antiswing-bench)
target_link_libraries(antiswing_bench PRIVATE antiswing::bench_node antiswing::bench_core antiswing::recording_core
  CLI11::CLI11 nlohmann_json::nlohmann_json)
antiswing_target_defaults(antiswing_bench)
