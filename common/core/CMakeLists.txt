# tandem_core: models, controllers, observers, catenary, trajectories, process logic.
# Links Eigen only: no DDS, files, clocks, logging or unseeded randomness in here.
file(GLOB TANDEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tandem_core STATIC ${TANDEM_CORE_SOURCES})
target_include_directories(tandem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_core PUBLIC Eigen3::Eigen)
