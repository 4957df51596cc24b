# tandem-netns-probe: a minimal Fast DDS participant that checks the deployment material (XML profiles,
# security directory, network namespaces) without the Tandem executables. Builds inside the project
# (add_subdirectory(netns/probe) from tests/) or standalone:
#   cmake -S tests/netns/probe -B build-probe && cmake --build build-probe
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(tandem_netns_probe LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()

set(_tandem_root ${CMAKE_CURRENT_LIST_DIR}/../../..)
# security.cpp is compiled here too (not taken from tandem_dds) so the probe needs nothing of the project
# but that one Fast-DDS-only source pair.
add_executable(tandem-netns-probe probe.cpp ${_tandem_root}/common/dds/src/security.cpp)
target_include_directories(tandem-netns-probe PRIVATE ${_tandem_root}/common/dds/include)
target_compile_options(tandem-netns-probe PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(tandem-netns-probe PRIVATE fastrtps fastcdr)
