add_subdirectory(antiswing)
add_subdirectory(bench)
