# tandem_live_server: the ground station's live server (HTTP page + Foxglove WebSocket on Boost.Beast, one thread).
# A library of the ground station's folder, not of common/: only the ground station serves a run live, and the
# server reaches the station only through the Submit callback (the station's own command path). It links the
# live channels (tandem_io), Boost's headers and spdlog, and no DDS, so its tests run it without a participant.
find_package(Threads REQUIRED)
add_library(tandem_live_server STATIC src/protocol.cpp src/live_server.cpp src/http_session.cpp src/ws_session.cpp)
target_include_directories(tandem_live_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_live_server PUBLIC tandem_io Boost::headers spdlog::spdlog nlohmann_json::nlohmann_json
                                                Threads::Threads)
include(${PROJECT_SOURCE_DIR}/cmake/TandemGuards.cmake)
tandem_forbid_links(tandem_live_server "tandem_dds" "tandem_idl" "tandem_app" "fastrtps" "fastcdr")

# The live page, served by the ground station from share/tandem/web beside bin/: web/page, uPlot and three.js
# (a 3-D run's view: its ES module and the core it imports, nothing else of the package) from the npm packages
# in web/node_modules (cd web && npm ci --ignore-scripts; no internet at run time).
set(TANDEM_WEB_SHARE ${CMAKE_BINARY_DIR}/share/tandem/web)
set(_page ${PROJECT_SOURCE_DIR}/web/page)
set(_uplot ${PROJECT_SOURCE_DIR}/web/node_modules/uplot/dist)
set(_three ${PROJECT_SOURCE_DIR}/web/node_modules/three/build)
set(_web_sources ${_page}/index.html ${_page}/app.js ${_page}/view3d.js ${_page}/style.css)
if(EXISTS ${_uplot}/uPlot.iife.min.js AND EXISTS ${_uplot}/uPlot.min.css)
  list(APPEND _web_sources ${_uplot}/uPlot.iife.min.js ${_uplot}/uPlot.min.css)
else()
  message(WARNING "web/node_modules/uplot is missing: the live page will have no plots. Install it with "
                  "'cd web && npm ci --ignore-scripts' (deploy/bootstrap.sh does), then configure again.")
endif()
if(EXISTS ${_three}/three.module.js AND EXISTS ${_three}/three.core.js)
  list(APPEND _web_sources ${_three}/three.module.js ${_three}/three.core.js)
else()
  message(WARNING "web/node_modules/three is missing: the live page will draw no 3-D view of a dimension: 3 "
                  "run. Install it with 'cd web && npm ci --ignore-scripts' (deploy/bootstrap.sh does), then "
                  "configure again.")
endif()
set(_web_outputs "")
foreach(src IN LISTS _web_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${TANDEM_WEB_SHARE}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${TANDEM_WEB_SHARE}/${name}
    DEPENDS ${src} COMMENT "live page: ${name}" VERBATIM)
  list(APPEND _web_outputs ${TANDEM_WEB_SHARE}/${name})
endforeach()
add_custom_target(tandem_live_page ALL DEPENDS ${_web_outputs})
install(FILES ${_web_outputs} DESTINATION share/tandem/web)
