# tandem-base-uav: the DDS node around tandem_base_logic (included by tandem_process_folder in base_uav/CMakeLists.txt).
tandem_process_node(tandem-base-uav LOGIC tandem_base_logic SOURCES src/main.cpp src/base_node.cpp)
