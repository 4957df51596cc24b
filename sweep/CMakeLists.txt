# tandem_sweep_logic: sweep files, run expansion and draws, sharding, results rows and merge, one run's
# evaluation, the figures' gnuplot scripts. tandem-sweep: its command line (threads, progress, run folder).
file(GLOB TANDEM_SWEEP_LOGIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER TANDEM_SWEEP_LOGIC_SOURCES EXCLUDE REGEX "/src/(main|executor|sweep_files)\\.cpp$")
add_library(tandem_sweep_logic STATIC ${TANDEM_SWEEP_LOGIC_SOURCES})
target_include_directories(tandem_sweep_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_sweep_logic PUBLIC tandem_sim tandem_io yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(tandem_sweep_logic PRIVATE TANDEM_VERSION="${PROJECT_VERSION}")

find_package(Threads REQUIRED)
add_executable(tandem-sweep src/main.cpp src/executor.cpp src/sweep_files.cpp)
target_link_libraries(tandem-sweep PRIVATE tandem_sweep_logic Threads::Threads)
