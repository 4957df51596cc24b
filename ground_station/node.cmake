# tandem-ground-station: the DDS node around tandem_station_logic (included by tandem_process_folder in
# ground_station/CMakeLists.txt).
tandem_process_node(tandem-ground-station LOGIC tandem_station_logic
  SOURCES src/main.cpp src/station_node.cpp src/station_run.cpp src/station_record.cpp src/command_desk.cpp src/commands.cpp
          src/command_server.cpp
          src/live_options.cpp)
target_link_libraries(tandem-ground-station PRIVATE tandem_live_server)
add_dependencies(tandem-ground-station tandem_live_page)
