# tandem_app: the process shell of the four participants: command line, logger (log folder), signals,
# real-time priority, loading the scenario and participant_main. Links the transport (tandem_dds) and the
# files (tandem_io); neither of those links it.
add_library(tandem_app STATIC src/options.cpp src/process.cpp)
target_include_directories(tandem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_app PUBLIC tandem_dds tandem_io spdlog::spdlog)
