# Recording and live view (docs/recording.md): MCAP writer/reader, IDL schema and CDR
# decoding, Foxglove WebSocket protocol (core, no DDS); the Cyclone DDS recorder and live
# view, antiswing-record (node).
add_subdirectory(core)
if(ANTISWING_WITH_DDS)
  add_subdirectory(node)
endif()
