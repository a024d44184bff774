# PWM output port for ESCs (docs/mixer.md): the thrust-to-pulse curve (pure, used by the
# simulator core too), the port interfaces, the Linux sysfs implementation and an in-memory one.
add_library(antiswing_pwm_curve STATIC src/esc_curve.cpp)
add_library(antiswing::pwm_curve ALIAS antiswing_pwm_curve)
target_include_directories(antiswing_pwm_curve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_pwm_curve PUBLIC antiswing::config)
antiswing_target_defaults(antiswing_pwm_curve)

add_library(antiswing_pwm STATIC src/sysfs_pwm.cpp src/memory_pwm.cpp)
add_library(antiswing::pwm ALIAS antiswing_pwm)
target_include_directories(antiswing_pwm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_pwm PUBLIC antiswing::pwm_curve)
antiswing_target_defaults(antiswing_pwm)

antiswing_add_gtest(antiswing_pwm_test SOURCES test/pwm_test.cpp LIBS antiswing::pwm LABELS unit)
