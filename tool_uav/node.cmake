# tandem-tool-uav: the DDS node around tandem_tool_logic (included by tandem_process_folder in tool_uav/CMakeLists.txt).
tandem_process_node(tandem-tool-uav LOGIC tandem_tool_logic SOURCES src/main.cpp src/tool_node.cpp)
