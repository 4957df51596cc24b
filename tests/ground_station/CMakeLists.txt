# The ground station's station logic without DDS: step assembly, stream alarms, run report, rejoin from rows on disk,
# the decisions about its peers (wait, start, rejoin, end of the recording).
add_executable(tandem_station_logic_tests test_step_assembly.cpp test_station_report.cpp test_peer_watch.cpp)
target_link_libraries(tandem_station_logic_tests PRIVATE tandem_station_logic GTest::gtest_main)
gtest_discover_tests(tandem_station_logic_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
