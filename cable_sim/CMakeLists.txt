# Pure logic (links tandem_core only): used by the in-process runner and by the DDS node.
add_library(tandem_cable_logic STATIC src/cable_logic.cpp)
target_include_directories(tandem_cable_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_cable_logic PUBLIC tandem_core)

# ---- DDS node (owned by the distributed layer) ----
if(TANDEM_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
endif()
