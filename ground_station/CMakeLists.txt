# ---- DDS node (owned by the distributed layer) ----
if(TANDEM_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
endif()
