add_library(tandem_sim STATIC src/lockstep.cpp)
target_include_directories(tandem_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_sim PUBLIC tandem_base_logic tandem_tool_logic tandem_cable_logic)
