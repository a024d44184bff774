# antiswing-imu: the IMU reader process (docs/imu.md).
add_library(antiswing_imu_node STATIC src/iio_source.cpp src/imu_node.cpp)
add_library(antiswing::imu_node ALIAS antiswing_imu_node)
target_include_directories(antiswing_imu_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_imu_node PUBLIC antiswing::imu_core antiswing::bus antiswing::runtime)
antiswing_target_defaults(antiswing_imu_node)

add_executable(antiswing_imu src/main.cpp)
set_target_properties(antiswing_imu PROPERTIES OUTPUT_NAME antiswing-imu)
target_link_libraries(antiswing_imu PRIVATE antiswing::imu_node antiswing::bus_fastdds)
antiswing_target_defaults(antiswing_imu)

# Functional: the IIO port on a temporary sysfs tree and the node on the FakeBus.
antiswing_add_gtest(antiswing_imu_node_test SOURCES test/iio_source_test.cpp test/imu_node_test.cpp
  LIBS antiswing::imu_node LABELS functional)

# Integration: the process over Fast DDS on loopback, on a temporary sysfs tree.
antiswing_add_gtest(antiswing_imu_process_test SOURCES test/imu_process_test.cpp
  LIBS antiswing::test_support antiswing::bus_fastdds antiswing::imu_core LABELS integration)
target_compile_definitions(antiswing_imu_process_test PRIVATE IMU_BIN="$<TARGET_FILE:antiswing_imu>")
add_dependencies(antiswing_imu_process_test antiswing_imu)
