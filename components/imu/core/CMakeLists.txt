# IMU core: IIO scan-element types and record layout, raw-to-SI conversion, sensor-to-body axes.
add_library(antiswing_imu_core STATIC src/iio_scan.cpp src/imu_conversion.cpp)
add_library(antiswing::imu_core ALIAS antiswing_imu_core)
target_include_directories(antiswing_imu_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_imu_core PUBLIC antiswing::math)
antiswing_target_defaults(antiswing_imu_core)

antiswing_add_gtest(antiswing_imu_core_test SOURCES test/iio_scan_test.cpp LIBS antiswing::imu_core)
