# The shape every process folder (base_uav/, tool_uav/, cable_sim/, ground_station/) shares: a pure logic library,
# always built (the in-process runner links it), and, when the DDS participants are built, the folder's node.cmake
# (owned by the distributed layer), which adds the executable with tandem_process_node().
include_guard(GLOBAL)

# tandem_process_folder(LOGIC SOURCES src... [INCLUDES dir...] [LINKS lib...]): the static library LOGIC from
# SOURCES (paths relative to the folder), with the folder's include/ (and INCLUDES) public, linking tandem_core
# (and LINKS); then the folder's node.cmake, if TANDEM_BUILD_DDS and it has one.
function(tandem_process_folder logic)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;INCLUDES;LINKS")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_SOURCES)
    message(FATAL_ERROR "tandem_process_folder(${logic} SOURCES ...): unexpected '${arg_UNPARSED_ARGUMENTS}'")
  endif()
  add_library(${logic} STATIC ${arg_SOURCES})
  set(includes ${CMAKE_CURRENT_SOURCE_DIR}/include)
  foreach(dir IN LISTS arg_INCLUDES)
    list(APPEND includes ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
  endforeach()
  target_include_directories(${logic} PUBLIC ${includes})
  target_link_libraries(${logic} PUBLIC tandem_core ${arg_LINKS})
  if(TANDEM_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
  endif()
endfunction()

# tandem_process_node(EXECUTABLE LOGIC logic SOURCES src...): the DDS node around a folder's logic library, from
# SOURCES (relative to the folder), linking the logic, the process shell (tandem_app) and Boost's headers.
function(tandem_process_node exe)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LOGIC" "SOURCES")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_LOGIC OR NOT arg_SOURCES)
    message(FATAL_ERROR "tandem_process_node(${exe} LOGIC lib SOURCES ...): unexpected '${arg_UNPARSED_ARGUMENTS}'")
  endif()
  add_executable(${exe} ${arg_SOURCES})
  target_link_libraries(${exe} PRIVATE ${arg_LOGIC} tandem_app Boost::headers)
endfunction()
