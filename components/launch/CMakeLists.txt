# The graph and its launcher (docs/graph.md): core = graph files, checks, start order, plan;
# node = antiswing-launch, the process supervisor; lockstep = the graph composed in one process.
add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
  add_subdirectory(lockstep)  # the same graph in one process (eval, tune)
endif()
