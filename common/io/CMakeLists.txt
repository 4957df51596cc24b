# tandem_io: scenario files (yaml-cpp), run folders (CSV, summary.json, gnuplot figure).
file(GLOB TANDEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tandem_io STATIC ${TANDEM_IO_SOURCES})
target_include_directories(tandem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_io PUBLIC tandem_core yaml-cpp nlohmann_json::nlohmann_json)
