# Station logic (pure: step assembly, stream alarms, peer decisions, run report, run folder; links tandem_core and
# tandem_io, no DDS): used by the DDS node (node.cmake) and unit-tested without a participant.
include(${PROJECT_SOURCE_DIR}/cmake/TandemProcess.cmake)
# The live server (live/): a library of its own, linked by the node (node.cmake).
if(TANDEM_BUILD_DDS)
  add_subdirectory(live)
endif()
tandem_process_folder(tandem_station_logic
  SOURCES src/step_assembly.cpp src/stream_alarms.cpp src/peer_watch.cpp src/run_report.cpp src/station_folder.cpp
  INCLUDES src
  LINKS tandem_io nlohmann_json::nlohmann_json)

# The station logic stays free of the middleware, threads' frameworks and logging (checked over its link closure).
include(${PROJECT_SOURCE_DIR}/cmake/TandemGuards.cmake)
tandem_forbid_links(tandem_station_logic "tandem_dds" "tandem_idl" "fastrtps" "fastcdr" "Boost::.*" "spdlog::.*")
