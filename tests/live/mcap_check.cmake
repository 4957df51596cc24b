# live.mcap_check: the run.mcap of a tandem-sim lockstep run read back by @mcap/core's indexed reader and compared
# with the run's CSV files (tests/live/mcap_check.mjs). Needs Node and web/node_modules, which deploy/bootstrap.sh
# installs (apt nodejs, npm ci in web/); without them the test fails and says so, it is never skipped.
find_program(TANDEM_NODE node)
if(TANDEM_NODE)
  add_test(NAME live.mcap_check
           COMMAND ${TANDEM_NODE} ${CMAKE_CURRENT_LIST_DIR}/mcap_check.mjs $<TARGET_FILE:tandem-sim> ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME live.mcap_check COMMAND bash -c "echo 'live.mcap_check: node not found: run deploy/bootstrap.sh' >&2; exit 1")
endif()
set_tests_properties(live.mcap_check PROPERTIES LABELS "live" TIMEOUT 300)
