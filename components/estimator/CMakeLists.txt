add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
endif()
