# antiswing::eval: flights of the composed graph (graph_flight.cpp on antiswing::lockstep), their
# metrics, the tuner and the report writers; the `antiswing` tool (eval, tune, config-docs) on
# top. The composed graph needs the node classes and the bus, so this folder is built with DDS
# only (the `cores` preset has no eval).
if(NOT ANTISWING_WITH_DDS)
  return()
endif()
add_library(antiswing_eval STATIC
  src/metrics.cpp
  src/graph_flight.cpp
  src/cost.cpp
  src/tune.cpp
  src/eval.cpp
  src/report.cpp
  src/cmaes.cpp
  src/envelope.cpp
  src/margins.cpp
  src/parallel.cpp)
add_library(antiswing::eval ALIAS antiswing_eval)
target_include_directories(antiswing_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_eval PUBLIC antiswing::controller_core antiswing::mixer_core antiswing::simulator_core
  antiswing::estimator_core antiswing::config antiswing::lockstep fmt::fmt PRIVATE antiswing::recording_core
  nlohmann_json::nlohmann_json spdlog::spdlog)
antiswing_target_defaults(antiswing_eval)

add_executable(antiswing src/main.cpp)
target_link_libraries(antiswing PRIVATE antiswing::eval antiswing::runtime_cli CLI11::CLI11 fmt::fmt spdlog::spdlog)
antiswing_target_defaults(antiswing)

antiswing_add_gtest(antiswing_eval_test SOURCES test/eval_test.cpp LIBS antiswing::eval antiswing::recording_core nlohmann_json::nlohmann_json
  LABELS functional)
target_compile_definitions(antiswing_eval_test PRIVATE ANTISWING_TOOL="$<TARGET_FILE:antiswing>")
add_dependencies(antiswing_eval_test antiswing)

if(ANTISWING_BUILD_BENCHMARKS)
  add_executable(controller_bench bench/controller_bench.cpp)
  antiswing_target_defaults(controller_bench)
  target_link_libraries(controller_bench PRIVATE antiswing::eval antiswing::config benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(controller_bench PRIVATE ANTISWING_SOURCE_DIR="${ANTISWING_SOURCE_DIR}")
endif()

antiswing_add_gtest(antiswing_search_envelope_test SOURCES test/search_envelope_test.cpp
  LIBS antiswing::eval antiswing::config LABELS unit)
antiswing_add_gtest(antiswing_margins_test SOURCES test/margins_test.cpp LIBS antiswing::eval LABELS unit)
# The report pipeline of docs/results.md in its short form (2 seeds, 4 s; docs/ untouched):
# a change that breaks deploy/reproduce.sh or the eval's outputs fails here.
add_test(NAME reproduce_short
  COMMAND ${ANTISWING_SOURCE_DIR}/deploy/reproduce.sh --short --bin $<TARGET_FILE_DIR:antiswing>
    --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_short)
set_tests_properties(reproduce_short PROPERTIES LABELS functional TIMEOUT 120)
# The eval writes MCAP (issue 10): a flight of the composed graph, recorded with --mcap, gives
# `antiswing info` its channels and `antiswing plot` the thesis's three figures and the safety
# state, from the recording alone (the same plotting as for a launched flight's recording).
add_test(NAME eval_mcap_plot
  COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf \"$d\"' EXIT; t='$<TARGET_FILE:antiswing>';
    \"$t\" --root '${ANTISWING_SOURCE_DIR}' --log-level error eval --scenario config/scenarios/hover_push_wind.yaml --controller pid --seeds 1 --duration 4 --mcap --no-plots --out \"$d\" > /dev/null;
    \"$t\" info \"$d/mcap/pid/seed_0.mcap\" | grep -q 'sim/ground_truth';
    \"$t\" info \"$d/mcap/pid/seed_0.mcap\" | grep -q 'summary:     yes';
    \"$t\" plot \"$d/mcap/pid/seed_0.mcap\" --out \"$d/plots\" > /dev/null;
    for f in position_error attitude_error swing_angles safety_state; do test -s \"$d/plots/$f.png\"; done; echo ok")
set_tests_properties(eval_mcap_plot PROPERTIES LABELS functional TIMEOUT 120)
