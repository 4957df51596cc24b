include(GoogleTest)

# Unit tests mirror common/core: every tests/unit/test_*.cpp joins one executable.
file(GLOB TANDEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
if(TANDEM_UNIT_TESTS)
  add_executable(tandem_unit_tests ${TANDEM_UNIT_TESTS})
  target_link_libraries(tandem_unit_tests PRIVATE tandem_core tandem_io tandem_sim GTest::gtest_main)
  target_compile_definitions(tandem_unit_tests PRIVATE
    TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANDEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(tandem_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# Layering: no file under common/ includes a header of a process folder (the link side is checked at configure
# time, CMakeLists.txt). Sources only, no build needed.
add_test(NAME layering.includes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.includes PROPERTIES LABELS "unit;layering" TIMEOUT 60)

include(${CMAKE_CURRENT_SOURCE_DIR}/live/mcap_check.cmake)

add_subdirectory(integration)
add_subdirectory(ground_station)
add_subdirectory(sweep)
# The sanitizer builds' canaries and their ThreadSanitizer target (empty in other builds).
add_subdirectory(sanitizers)
if(TANDEM_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(live)
  add_subdirectory(netns)
endif()
if(TANDEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
