# live.mcap_check*: the run.mcap of a tandem-sim lockstep run read back by @mcap/core's indexed reader and compared
# with the run's CSV files (tests/live/mcap_check.mjs; a 3-D run's channels: mcap_space.mjs). Needs Node and
# web/node_modules, which deploy/bootstrap.sh installs (apt nodejs, npm ci in web/); without them the tests fail and
# say so, they are never skipped. In process: no port, no DDS.
find_program(TANDEM_NODE node)
# tandem_mcap_check(NAME [SCENARIO CONTROLLER]): live.NAME checks the run of SCENARIO (default paper.yaml, EHGO).
function(tandem_mcap_check name)
  if(TANDEM_NODE)
    add_test(NAME live.${name}
             COMMAND ${TANDEM_NODE} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mcap_check.mjs $<TARGET_FILE:tandem-sim>
                     ${PROJECT_SOURCE_DIR} ${ARGN})
  else()
    add_test(NAME live.${name} COMMAND bash -c "echo 'live.${name}: node not found: run deploy/bootstrap.sh' >&2; exit 1")
  endif()
  set_tests_properties(live.${name} PROPERTIES LABELS "live" TIMEOUT 300)
endfunction()

tandem_mcap_check(mcap_check)                                                           # planar: paper, EHGO
tandem_mcap_check(mcap_check3d deploy/scenarios/paper3d.yaml both)                      # 3-D: SF and EHGO
tandem_mcap_check(mcap_check3d_dynamic_base deploy/scenarios/dynamic_base3d.yaml ehgo)  # 3-D base with an attitude
