# antiswing::bus: typed publish/subscribe for nodes (bus.hpp, endpoint.hpp), the topic table
# (topic_names.hpp, topics.hpp), an in-memory FakeBus for functional tests, the DDS profile
# lookup. DDS implementations: antiswing::bus_fastdds (FastDdsBus) and antiswing::bus_cyclone
# (CycloneParticipant, C API). See docs/dds.md.

# Where the source tree's config/dds is, for binaries run from the build tree (build tree only).
configure_file(src/build_paths.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/antiswing/bus/build_paths.hpp @ONLY)

# Vendor-neutral parts shared by both DDS sides (no middleware library).
add_library(antiswing_bus_common STATIC src/dds_profiles.cpp)
add_library(antiswing::bus_common ALIAS antiswing_bus_common)
target_include_directories(antiswing_bus_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
antiswing_target_defaults(antiswing_bus_common)

add_library(antiswing_bus STATIC src/fake_bus.cpp src/memory_bus.cpp)
add_library(antiswing::bus ALIAS antiswing_bus)
target_link_libraries(antiswing_bus PUBLIC antiswing::bus_common antiswing::msgs_fastdds)
antiswing_target_defaults(antiswing_bus)

add_library(antiswing_bus_fastdds STATIC src/fastdds_bus.cpp)
add_library(antiswing::bus_fastdds ALIAS antiswing_bus_fastdds)
target_link_libraries(antiswing_bus_fastdds PUBLIC antiswing::bus fastrtps)
antiswing_target_defaults(antiswing_bus_fastdds)

add_library(antiswing_bus_cyclone STATIC src/cyclone.cpp)
add_library(antiswing::bus_cyclone ALIAS antiswing_bus_cyclone)
target_link_libraries(antiswing_bus_cyclone PUBLIC antiswing::bus_common antiswing::msgs_cyclone)
antiswing_target_defaults(antiswing_bus_cyclone)

antiswing_add_gtest(antiswing_bus_test SOURCES test/fake_bus_test.cpp LIBS antiswing::bus LABELS unit)
antiswing_add_gtest(antiswing_bus_dds_test SOURCES test/dds_bus_test.cpp
  LIBS antiswing::bus_fastdds antiswing::bus_cyclone LABELS functional)
# The lockstep runner's in-memory bus (delivery on the simulated clock, per-topic latency, no record).
antiswing_add_gtest(antiswing_bus_memory_test SOURCES test/memory_bus_test.cpp LIBS antiswing::bus LABELS unit)
