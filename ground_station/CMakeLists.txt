# Station logic (pure: step assembly, stream alarms, peer decisions, run report, run folder; links tandem_core and
# tandem_io, no DDS): used by the DDS node and unit-tested without a participant.
add_library(tandem_station_logic STATIC
  src/step_assembly.cpp
  src/stream_alarms.cpp
  src/run_report.cpp
  src/station_folder.cpp
  src/peer_watch.cpp)
target_include_directories(tandem_station_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_station_logic PUBLIC tandem_core tandem_io nlohmann_json::nlohmann_json)

# ---- DDS node (owned by the distributed layer) ----
if(TANDEM_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
endif()

# The station logic stays free of the middleware, threads' frameworks and logging (checked over its link closure).
include(${PROJECT_SOURCE_DIR}/cmake/TandemGuards.cmake)
tandem_forbid_links(tandem_station_logic "tandem_dds" "tandem_idl" "fastrtps" "fastcdr" "Boost::.*" "spdlog::.*")
