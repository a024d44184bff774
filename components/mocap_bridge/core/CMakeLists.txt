# The mocap bridge's core: NatNet datagrams -> poses in W and a diagnosed state (no DDS, no sockets).
add_library(antiswing_mocap_bridge_core STATIC src/bridge_core.cpp)
add_library(antiswing::mocap_bridge_core ALIAS antiswing_mocap_bridge_core)
target_include_directories(antiswing_mocap_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_mocap_bridge_core PUBLIC antiswing::natnet)
antiswing_target_defaults(antiswing_mocap_bridge_core)

antiswing_add_gtest(antiswing_mocap_bridge_core_test SOURCES test/bridge_core_test.cpp
  LIBS antiswing::mocap_bridge_core LABELS unit)
