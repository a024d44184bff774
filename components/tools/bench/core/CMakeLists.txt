# antiswing::bench_core: latency statistics, the graph's chain from recorded stamps, period
# statistics (docs/performance.md). No DDS, no clock.
add_library(antiswing_bench_core STATIC src/latency.cpp)
add_library(antiswing::bench_core ALIAS antiswing_bench_core)
target_include_directories(antiswing_bench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
antiswing_target_defaults(antiswing_bench_core)

antiswing_add_gtest(antiswing_bench_core_test SOURCES test/latency_test.cpp LIBS antiswing::bench_core LABELS unit)
