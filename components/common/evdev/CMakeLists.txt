# The input-event-stream port (evdev devices, FIFOs, memory) and the evdev frame decoder,
# shared by the swing sensor (reader) and the simulator (FIFO writer). docs/swing_sensor.md.
add_library(antiswing_evdev STATIC src/input_event.cpp src/abs_frame.cpp src/event_stream.cpp)
add_library(antiswing::evdev ALIAS antiswing_evdev)
target_include_directories(antiswing_evdev PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
antiswing_target_defaults(antiswing_evdev)

antiswing_add_gtest(antiswing_evdev_test SOURCES test/evdev_test.cpp LIBS antiswing::evdev LABELS unit)
