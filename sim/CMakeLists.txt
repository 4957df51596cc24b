# tandem_sim: the in-process runner, the three processes' logic wired by direct calls in the exchange order of
# the distributed lockstep run (the reference). tandem-sim: its command line, build/bin/tandem-sim.
add_library(tandem_sim STATIC src/lockstep.cpp)
target_include_directories(tandem_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_sim PUBLIC tandem_base_logic tandem_tool_logic tandem_cable_logic)

add_executable(tandem-sim src/main.cpp)
target_link_libraries(tandem-sim PRIVATE tandem_sim tandem_io)
