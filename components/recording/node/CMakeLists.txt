# antiswing-record (docs/recording.md): recorder, info, plot, repair and the Foxglove live view
# on Cyclone DDS. The WebSocket transport is its own C++17 library (websocketpp 0.8 does not
# build as C++20) behind a header free of websocketpp types.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(antiswing_recording_ws STATIC src/ws_transport.cpp)
target_include_directories(antiswing_recording_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_recording_ws PRIVATE Boost::headers)
set_target_properties(antiswing_recording_ws PROPERTIES CXX_STANDARD 17)
antiswing_target_defaults(antiswing_recording_ws)

add_library(antiswing_recording_node STATIC src/recording_node.cpp src/cyclone_cdr.cpp)
add_library(antiswing::recording_node ALIAS antiswing_recording_node)
target_include_directories(antiswing_recording_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_recording_node PUBLIC antiswing::recording_core antiswing::bus_cyclone antiswing::runtime
  antiswing_recording_ws)
antiswing_target_defaults(antiswing_recording_node)

add_executable(antiswing_record src/main.cpp)
set_target_properties(antiswing_record PROPERTIES OUTPUT_NAME antiswing-record)
target_link_libraries(antiswing_record PRIVATE antiswing::recording_node)
antiswing_target_defaults(antiswing_record)

# Test publisher (and sim/command listener) on Cyclone DDS with values the tests can predict.
add_executable(antiswing_recording_test_publisher test/test_publisher.cpp)
target_link_libraries(antiswing_recording_test_publisher PRIVATE antiswing::bus_cyclone antiswing::runtime)
antiswing_target_defaults(antiswing_recording_test_publisher)

# Functional: the nodes with in-memory ports and a real loopback WebSocket.
antiswing_add_gtest(antiswing_recording_node_test SOURCES test/recording_node_test.cpp
  LIBS antiswing::recording_node nlohmann_json::nlohmann_json LABELS functional)

# Integration: the processes over Cyclone DDS on loopback, checked with the project's reader.
antiswing_add_gtest(antiswing_recording_process_test SOURCES test/recording_process_test.cpp
  LIBS antiswing::test_support antiswing::recording_core antiswing::bus_common LABELS integration)
target_compile_definitions(antiswing_recording_process_test PRIVATE
  RECORD_BIN="$<TARGET_FILE:antiswing_record>" PUBLISHER_BIN="$<TARGET_FILE:antiswing_recording_test_publisher>")
add_dependencies(antiswing_recording_process_test antiswing_record antiswing_recording_test_publisher)

# Independent verification (docs/recording.md): @mcap/core reads recordings and
# @foxglove/ws-protocol talks to the live view. The npm packages (tests/recording/package.json
# and package-lock.json: exact versions, integrity hashes) are installed by the build, outside
# the tests' network namespace; an unreachable registry fails the build with a clear message.
option(ANTISWING_NPM_TESTS "Install @mcap/core and @foxglove/ws-protocol with npm at build time and run the independent-reader tests" ON)
if(ANTISWING_NPM_TESTS)
  find_program(NODE_EXECUTABLE node REQUIRED)
  set(js_src ${ANTISWING_SOURCE_DIR}/tests/recording)
  set(npm_dir ${CMAKE_BINARY_DIR}/recording_npm)
  foreach(js common.mjs mcap_verify.mjs ws_verify.mjs)
    configure_file(${js_src}/${js} ${npm_dir}/${js} COPYONLY)
  endforeach()
  add_custom_command(
    OUTPUT ${npm_dir}/npm_ci.stamp
    COMMAND bash ${js_src}/npm_install.sh ${js_src} ${npm_dir} ${npm_dir}/npm_ci.stamp
    DEPENDS ${js_src}/package.json ${js_src}/package-lock.json ${js_src}/npm_install.sh
    COMMENT "npm ci: @mcap/core, @foxglove/ws-protocol, @foxglove/cdr, fzstd, ws (tests/recording/package-lock.json)"
    VERBATIM)
  add_custom_target(antiswing_recording_npm ALL DEPENDS ${npm_dir}/npm_ci.stamp)

  add_test(NAME recording_mcap_independent_reader
    COMMAND ${NODE_EXECUTABLE} ${npm_dir}/mcap_verify.mjs --record $<TARGET_FILE:antiswing_record>
      --publisher $<TARGET_FILE:antiswing_recording_test_publisher> --dir ${CMAKE_CURRENT_BINARY_DIR}/mcap_verify_out
      --domain 112)
  add_test(NAME recording_foxglove_ws_client
    COMMAND ${NODE_EXECUTABLE} ${npm_dir}/ws_verify.mjs --record $<TARGET_FILE:antiswing_record>
      --publisher $<TARGET_FILE:antiswing_recording_test_publisher> --domain 113)
  set_tests_properties(recording_mcap_independent_reader recording_foxglove_ws_client PROPERTIES
    LABELS integration TIMEOUT 120 REQUIRED_FILES ${npm_dir}/npm_ci.stamp)
endif()

# Documentation figures (docs/recording.md): flies a scenario with the eval's closed loop and
# publishes the flight on Cyclone DDS for antiswing-record to record. Not a test; not installed.
add_executable(antiswing_recording_flight_publisher test/flight_publisher.cpp)
target_link_libraries(antiswing_recording_flight_publisher PRIVATE antiswing::eval antiswing::bus_cyclone antiswing::runtime)
target_compile_definitions(antiswing_recording_flight_publisher PRIVATE ANTISWING_SOURCE_DIR="${ANTISWING_SOURCE_DIR}")
antiswing_target_defaults(antiswing_recording_flight_publisher)
