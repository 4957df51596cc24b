# tandem-tool-uav: the DDS node around tandem_tool_logic (included by tool_uav/CMakeLists.txt).
add_executable(tandem-tool-uav ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/tool_node.cpp)
target_link_libraries(tandem-tool-uav PRIVATE tandem_tool_logic tandem_app Boost::headers)
