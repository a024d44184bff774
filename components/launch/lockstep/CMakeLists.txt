# antiswing::lockstep: the graph composed in one process (docs/graph.md, "Lockstep"): every
# component's node class on the in-memory bus, stepped on a manual clock in simulated time.
add_library(antiswing_lockstep STATIC src/lockstep.cpp)
add_library(antiswing::lockstep ALIAS antiswing_lockstep)
target_include_directories(antiswing_lockstep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_lockstep PUBLIC antiswing::launch_core antiswing::bus antiswing_simulator_node
  antiswing::mocap_bridge_node antiswing::swing_node antiswing::estimator_node antiswing::controller_node
  antiswing::mixer_node antiswing::safety_monitor_bus)
antiswing_target_defaults(antiswing_lockstep)

antiswing_add_gtest(antiswing_lockstep_test SOURCES test/lockstep_test.cpp LIBS antiswing::lockstep LABELS functional)
