cmake_minimum_required(VERSION 3.25)
project(tandem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TANDEM_BUILD_DDS "Build the Fast DDS participants" ON)
option(TANDEM_BUILD_TESTS "Build tests" ON)
option(TANDEM_BUILD_BENCHMARKS "Build benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# TANDEM_SANITIZE=address,undefined | thread: the sanitizer builds of tests/sanitizers/run.sh.
include(cmake/TandemSanitize.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)

if(TANDEM_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_package(Boost REQUIRED)
  add_subdirectory(idl)
  add_subdirectory(common/dds)
  add_subdirectory(common/app)
endif()

add_subdirectory(common/core)
add_subdirectory(common/io)
# Each process folder builds its pure *_logic library always and its DDS node when TANDEM_BUILD_DDS.
add_subdirectory(base_uav)
add_subdirectory(tool_uav)
add_subdirectory(cable_sim)
add_subdirectory(ground_station)
# Above the process folders: the in-process runner (tandem_sim, tandem-sim) and the end-user tools.
add_subdirectory(sim)
add_subdirectory(sweep)
add_subdirectory(tools)

# What `deploy/bootstrap.sh run` builds: the programs a run starts and the live page they serve, no test, benchmark
# or tool (a first result on a fresh machine without compiling the tests; `bootstrap.sh test` builds all).
add_custom_target(tandem_run_programs)
foreach(t tandem-sim tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station tandem_live_page)
  if(TARGET ${t})
    add_dependencies(tandem_run_programs ${t})
  endif()
endforeach()

# The core must stay free of middleware: fail the configure step if anything but Eigen reaches its link closure.
include(cmake/TandemGuards.cmake)
tandem_require_links_only(tandem_core "Eigen3::Eigen")
# The transport owns no configuration: tandem_dds reaches neither the scenario files (tandem_io) nor yaml-cpp.
if(TARGET tandem_dds)
  tandem_forbid_links(tandem_dds tandem_io "yaml-cpp(::yaml-cpp)?")
endif()
# common/ depends on nothing above it: no common library reaches a process folder's library (base_uav/,
# tool_uav/, cable_sim/, ground_station/, sim/), whatever that library is called.
set(TANDEM_COMMON_LIBRARIES tandem_core tandem_io tandem_dds tandem_app tandem_idl)
foreach(lib IN LISTS TANDEM_COMMON_LIBRARIES)
  if(TARGET ${lib})
    tandem_forbid_links_except(${lib} "tandem_.*" ${TANDEM_COMMON_LIBRARIES})
  endif()
endforeach()

if(TANDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
