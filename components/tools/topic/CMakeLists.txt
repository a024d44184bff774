# The topic tools (docs/tools.md): core = the pure half (built-in topic tables, RxO rules,
# hz/delay statistics, sample formatting); node = antiswing-topic on Cyclone DDS, an
# independent observer of the Fast DDS graph, dispatched by `antiswing topic|safety|arm|...`.
add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
endif()
