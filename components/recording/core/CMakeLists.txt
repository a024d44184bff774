# antiswing::recording_core: MCAP (spec v0) writer and reader with zstd/lz4 chunks, repair,
# the IDL subset parser with include resolution, CDR decoding, flight-plot data, and the
# Foxglove WebSocket protocol state machine. No DDS, no sockets, no file I/O.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(nlohmann_json 3 REQUIRED)

add_library(antiswing_recording_core STATIC src/mcap.cpp src/idl.cpp src/flight_plot.cpp src/foxglove_protocol.cpp)
add_library(antiswing::recording_core ALIAS antiswing_recording_core)
target_include_directories(antiswing_recording_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_recording_core PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 nlohmann_json::nlohmann_json)
antiswing_target_defaults(antiswing_recording_core)

antiswing_add_gtest(antiswing_recording_core_test
  SOURCES test/mcap_test.cpp test/mcap_fuzz_test.cpp test/idl_test.cpp test/foxglove_protocol_test.cpp
    test/flight_plot_test.cpp
  LIBS antiswing::recording_core nlohmann_json::nlohmann_json LABELS unit)
