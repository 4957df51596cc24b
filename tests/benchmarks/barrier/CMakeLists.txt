# tandem-barrier: the bare lockstep step barrier (same transport, QoS and protocol as the run, no physics).
add_executable(tandem-barrier barrier.cpp)
target_link_libraries(tandem-barrier PRIVATE tandem_dds)
