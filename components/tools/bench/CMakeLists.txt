# The bench (issue 13, docs/performance.md): core = statistics and the chain from recorded
# stamps; node = antiswing-bench (Fast DDS ping-pong, recording analysis); bench = Google
# Benchmark of the mixer and the safety rules. deploy/bench.sh runs them all.
add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
endif()
if(ANTISWING_BUILD_BENCHMARKS)
  add_executable(stack_bench bench/stack_bench.cpp)
  antiswing_target_defaults(stack_bench)
  target_link_libraries(stack_bench PRIVATE antiswing::mixer_core antiswing::safety_core antiswing::simulator_core benchmark::benchmark
    benchmark::benchmark_main)
endif()
