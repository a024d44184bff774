add_subdirectory(math)
add_subdirectory(config)
add_subdirectory(natnet)
if(ANTISWING_WITH_DDS)
  add_subdirectory(bus)
endif()
add_subdirectory(runtime)  # its DDS parts only with ANTISWING_WITH_DDS
