# Messages of the antiswing graph. Code is generated at build time into the build tree
# (never committed): fastddsgen -> C++ types + PubSubTypes for Fast DDS (no type objects),
# idlc -> C types + topic descriptors for Cyclone DDS. See docs/dds.md.
#
# Include paths for users:
#   #include "antiswing/msg/fastdds/<file>PubSubTypes.h"   (antiswing::msgs_fastdds)
#   #include "antiswing/msg/cyclone/<file>.h"              (antiswing::msgs_cyclone)

set(ANTISWING_IDL_FILES
  mocap_pose
  imu_sample
  swing_raw
  swing_state
  vehicle_state
  setpoint
  control_wrench
  controller_status
  motor_command
  safety_status
  component_status
  sim_command
  sim_ground_truth
  allocation_status
  arming_command
  mixer_status
  mocap_status
)

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
find_program(IDLC_EXECUTABLE idlc HINTS ${CycloneDDS_DIR}/../../../bin REQUIRED)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(fast_dir ${gen_root}/antiswing/msg/fastdds)
set(cyc_dir ${gen_root}/antiswing/msg/cyclone)
file(MAKE_DIRECTORY ${fast_dir} ${cyc_dir})

set(fast_sources)
set(cyc_sources)
foreach(name IN LISTS ANTISWING_IDL_FILES)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  # One temporary directory per file: parallel fastddsgen runs must not share it.
  set(tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp/${name})
  file(MAKE_DIRECTORY ${tmp})
  set(fast_out
    ${fast_dir}/${name}.h ${fast_dir}/${name}.cxx
    ${fast_dir}/${name}PubSubTypes.h ${fast_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${fast_out}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${fast_dir} -t ${tmp} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND fast_sources ${fast_out})

  set(cyc_out ${cyc_dir}/${name}.h ${cyc_dir}/${name}.c)
  add_custom_command(
    OUTPUT ${cyc_out}
    COMMAND ${IDLC_EXECUTABLE} -t -o ${cyc_dir} ${idl}
    DEPENDS ${idl}
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND cyc_sources ${cyc_out})
endforeach()

# Generated code: no project warnings, include dirs SYSTEM so -Werror users are not hit.
add_library(antiswing_msgs_fastdds STATIC ${fast_sources})
add_library(antiswing::msgs_fastdds ALIAS antiswing_msgs_fastdds)
target_include_directories(antiswing_msgs_fastdds SYSTEM PUBLIC ${gen_root} PRIVATE ${fast_dir})
target_link_libraries(antiswing_msgs_fastdds PUBLIC fastrtps fastcdr)
target_compile_options(antiswing_msgs_fastdds PRIVATE -w)
set_target_properties(antiswing_msgs_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(antiswing_msgs_cyclone STATIC ${cyc_sources})
add_library(antiswing::msgs_cyclone ALIAS antiswing_msgs_cyclone)
target_include_directories(antiswing_msgs_cyclone SYSTEM PUBLIC ${gen_root} PRIVATE ${cyc_dir})
target_link_libraries(antiswing_msgs_cyclone PUBLIC CycloneDDS::ddsc)
target_compile_options(antiswing_msgs_cyclone PRIVATE -w)
set_target_properties(antiswing_msgs_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
