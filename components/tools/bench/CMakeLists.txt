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

if(ANTISWING_WITH_DDS AND ANTISWING_BUILD_BENCHMARKS)
  # deploy/bench.sh --short: every stage of the bench once with tiny counts (checks that it
  # works, not its figures; docs/ untouched). It launches the whole graph: one at a time.
  add_test(NAME bench_short
    COMMAND bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/bench_short' && exec '${ANTISWING_SOURCE_DIR}/deploy/bench.sh' --short --bin '$<TARGET_FILE_DIR:antiswing_bench>' --work '${CMAKE_CURRENT_BINARY_DIR}/bench_short'")
  set_tests_properties(bench_short PROPERTIES LABELS "integration;bench" TIMEOUT 180
    RESOURCE_LOCK antiswing_flight_graph)
endif()
