# antiswing-estimator: the state-estimator process (thin adapter around antiswing::estimator_core).
# See docs/estimator.md.
add_library(antiswing_estimator_node STATIC src/estimator_node.cpp)
add_library(antiswing::estimator_node ALIAS antiswing_estimator_node)
target_include_directories(antiswing_estimator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_estimator_node PUBLIC antiswing::estimator_core antiswing::bus antiswing::runtime)
antiswing_target_defaults(antiswing_estimator_node)

add_executable(antiswing_estimator src/main.cpp)
set_target_properties(antiswing_estimator PROPERTIES OUTPUT_NAME antiswing-estimator)
target_link_libraries(antiswing_estimator PRIVATE antiswing::estimator_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_estimator)

# Functional: the node on the FakeBus.
antiswing_add_gtest(antiswing_estimator_node_test SOURCES test/estimator_node_test.cpp
  LIBS antiswing::estimator_node LABELS functional)

# Integration: the process over Fast DDS on loopback.
antiswing_add_gtest(antiswing_estimator_process_test SOURCES test/estimator_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds LABELS integration)
target_compile_definitions(antiswing_estimator_process_test PRIVATE
  ESTIMATOR_BIN="$<TARGET_FILE:antiswing_estimator>")
add_dependencies(antiswing_estimator_process_test antiswing_estimator)
