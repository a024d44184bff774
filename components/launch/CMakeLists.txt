# The graph and its launcher (docs/graph.md): core = graph files, checks, start order, plan;
# node = antiswing-launch, the process supervisor.
add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
endif()
