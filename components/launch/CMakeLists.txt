# The graph and its launcher (docs/graph.md): core = graph files, checks, start order, plan.
add_subdirectory(core)
