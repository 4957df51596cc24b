# tandem-base-uav: the DDS node around tandem_base_logic (included by base_uav/CMakeLists.txt).
add_executable(tandem-base-uav ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/base_node.cpp)
target_link_libraries(tandem-base-uav PRIVATE tandem_base_logic tandem_app Boost::headers)
