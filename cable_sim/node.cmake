# tandem-cable-sim: the DDS node around tandem_cable_logic (included by cable_sim/CMakeLists.txt).
add_executable(tandem-cable-sim ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/cable_node.cpp)
target_link_libraries(tandem-cable-sim PRIVATE tandem_cable_logic tandem_app Boost::headers)
