# Shared libraries first, then one folder per component (core/ and node/ inside).
add_subdirectory(common)
add_subdirectory(mixer)
add_subdirectory(simulator)
add_subdirectory(controller)
add_subdirectory(estimator)
add_subdirectory(tools)
