# tandem-ground-station: the DDS node around tandem_station_logic (included by ground_station/CMakeLists.txt).
add_executable(tandem-ground-station
  ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/station_node.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/station_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/commands.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/command_server.cpp)
target_link_libraries(tandem-ground-station PRIVATE tandem_station_logic tandem_app Boost::headers)
