# tandem_dds: participant/QoS helpers, IDL <-> core conversions, validators, the lockstep barrier, the
# run-control session shared by the four executables and the stepping participants' common shell.
# The only library besides tandem_idl that sees Fast DDS.
add_library(tandem_dds STATIC src/qos.cpp src/participant.cpp src/convert.cpp src/validate.cpp src/node.cpp src/run_protocol.cpp src/security.cpp
            src/stepping_shell.cpp src/step_ports.cpp src/dds_link.cpp src/priority.cpp src/plan_wire.cpp)
target_include_directories(tandem_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_dds PUBLIC tandem_idl tandem_core fastrtps fastcdr spdlog::spdlog)
target_link_libraries(tandem_dds PRIVATE Boost::headers)  # the real-time pacer's timer (stepping_shell.cpp)
