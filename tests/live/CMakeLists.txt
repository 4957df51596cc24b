# The live view (docs/ARCHITECTURE.md, "Live server"): the server's library in-process (unit; no DDS), and real
# runs watched by real clients (the npm packages @foxglove/ws-protocol over ws, puppeteer-core driving Debian's
# chromium). Multiprocess tests: label live, each on its own DDS domain (110-119, 160, 195-196)
# and its own live port (48000 + domain), under the CPU lock of the DDS tests. (live.mcap_check: mcap_check.cmake.)
add_executable(tandem_live_tests test_live_protocol.cpp test_live_server.cpp test_live_server3d.cpp)
target_link_libraries(tandem_live_tests PRIVATE tandem_live_server GTest::gtest_main)
gtest_discover_tests(tandem_live_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# tandem_live_script_test(NAME SCRIPT DOMAIN TIMEOUT_S [ARGS...]): live.NAME runs test_SCRIPT.sh ARGS on its own
# domain and port (48000 + DOMAIN), in work/NAME, under the CPU lock.
function(tandem_live_script_test name script domain timeout)
  add_test(NAME live.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_${script}.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${ARGN})
  set_tests_properties(live.${name} PROPERTIES LABELS live TIMEOUT ${timeout} RESOURCE_LOCK tandem_dds_cpu)
endfunction()
# (live.foxglove_realtime also carries label timing: a real-time run's deadlines, left out of the sanitized suite.)

tandem_live_script_test(options options 110 60)                     # bad --live-* options: exit 2 before DDS
tandem_live_script_test(foxglove_realtime foxglove_realtime 111 150)  # a real Foxglove client on a real-time run
set_tests_properties(live.foxglove_realtime PROPERTIES LABELS "live;timing")
tandem_live_script_test(lockstep_clients_0 lockstep_clients 112 150 0)  # lockstep: tool.csv identical with 0,
tandem_live_script_test(lockstep_clients_1 lockstep_clients 113 150 1)  # 1 and 3 clients (one of them stuck)
tandem_live_script_test(lockstep_clients_3 lockstep_clients 114 150 3)
tandem_live_script_test(page page 115 600)                          # the page in headless Chromium; screenshot
tandem_live_script_test(port_taken port_taken 116 120)              # a port in use: reported, the run goes on
tandem_live_script_test(refusals refusals 160 150)                  # a foreign page's requests refused, end to end
tandem_live_script_test(foxglove3d foxglove3d 195 150)              # 3-D: a Foxglove client's scenes equal the CSV
tandem_live_script_test(page3d page3d 196 600)                      # 3-D: the page in headless Chromium (WebGL)
