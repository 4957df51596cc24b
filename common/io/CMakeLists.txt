# tandem_io: scenario files (yaml-cpp), run folders (CSV, run.mcap, summary.json, gnuplot figure), live channels.
file(GLOB TANDEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The live channels' JSON schemas (schemas/<namespace>/<Name>.json, named "<namespace>.<Name>") are compiled in, so
# that the MCAP recording and the live server send the very text that is in the source tree.
file(GLOB TANDEM_LIVE_SCHEMAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/*/*.json)
set(TANDEM_SCHEMA_ENTRIES "")
foreach(schema_file IN LISTS TANDEM_LIVE_SCHEMAS)
  file(READ ${schema_file} schema_text)
  get_filename_component(schema_name ${schema_file} NAME_WE)
  get_filename_component(schema_dir ${schema_file} DIRECTORY)
  get_filename_component(schema_ns ${schema_dir} NAME)
  string(APPEND TANDEM_SCHEMA_ENTRIES "    {\"${schema_ns}.${schema_name}\", R\"tandemschema(${schema_text})tandemschema\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema_file})
endforeach()
configure_file(live_schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/live_schemas.cpp @ONLY)

add_library(tandem_io STATIC ${TANDEM_IO_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/live_schemas.cpp)
target_include_directories(tandem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_io PUBLIC tandem_core yaml-cpp nlohmann_json::nlohmann_json)
