# tandem-ground-station (included by ground_station/CMakeLists.txt).
add_executable(tandem-ground-station
  ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ground_station.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/commands.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/command_server.cpp)
target_link_libraries(tandem-ground-station PRIVATE tandem_app Boost::headers)
