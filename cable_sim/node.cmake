# tandem-cable-sim: the DDS node around tandem_cable_logic (included by tandem_process_folder in cable_sim/CMakeLists.txt).
tandem_process_node(tandem-cable-sim LOGIC tandem_cable_logic SOURCES src/main.cpp src/cable_node.cpp)
