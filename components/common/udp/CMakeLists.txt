# Datagram ports: the UDP socket and the in-memory network behind one interface (NatNet nodes).
add_library(antiswing_udp STATIC src/datagram_port.cpp)
add_library(antiswing::udp ALIAS antiswing_udp)
target_include_directories(antiswing_udp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
antiswing_target_defaults(antiswing_udp)

antiswing_add_gtest(antiswing_udp_test SOURCES test/datagram_port_test.cpp LIBS antiswing::udp LABELS unit)
