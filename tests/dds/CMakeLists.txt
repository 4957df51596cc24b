# Multiprocess DDS tests: each on its own DDS domain id (fixed here, 61-65; kill tests 67-70, real-time faults 71-72, dynamic base 73, model error 74, 3-D 75, 76, 78, 79; 60-79 reserved; run folders 80-82) so that parallel ctest runs
# never cross-talk; they share one CPU lock because four participants already fill two cores.
set(TANDEM_DDS_TEST_BIN ${CMAKE_BINARY_DIR}/bin)
# tandem_dds_script_tests(TIMEOUT_S [SKIP_RETURN_CODE N] NAME DOMAIN ...): dds.NAME runs test_NAME.sh on its own
# DDS domain, in work/NAME, under the CPU lock.
function(tandem_dds_script_tests timeout)
  set(extra "")
  if(ARGV1 STREQUAL "SKIP_RETURN_CODE")
    set(extra SKIP_RETURN_CODE ${ARGV2})
    list(REMOVE_AT ARGN 0 1)
  endif()
  list(LENGTH ARGN n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET ARGN ${i} name)
    list(GET ARGN ${j} domain)
    add_test(NAME dds.${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} ${domain}
              ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    set_tests_properties(dds.${name} PROPERTIES LABELS dds TIMEOUT ${timeout} RESOURCE_LOCK tandem_dds_cpu ${extra})
  endforeach()
endfunction()

tandem_dds_script_tests(150
  lockstep_identical 61
  disturbance 62
  waypoint_refused 63
  realtime 64
  missing_peer 65
  lease_option 66)
# dds.realtime holds the paper's tracking bound at 1 kHz in real time: it measures timing (label timing), which the
# sanitized run, several times slower, cannot keep; that run leaves it out (tests/sanitizers/run.sh).
set_tests_properties(dds.realtime PROPERTIES LABELS "dds;timing")

# Kill tests: each participant SIGKILLed mid-run in lockstep (test_kill.sh VICTIM), domains 67-70.
set(_kill_tests cable 67 base 68 tool 69 gs 70)
foreach(i RANGE 0 6 2)
  math(EXPR j "${i} + 1")
  list(GET _kill_tests ${i} victim)
  list(GET _kill_tests ${j} domain)
  add_test(NAME dds.kill_${victim}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_kill.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/kill_${victim} ${victim})
  set_tests_properties(dds.kill_${victim} PROPERTIES LABELS dds TIMEOUT 120 RESOURCE_LOCK tandem_dds_cpu)
endforeach()

# The dynamic base in lockstep: identical to the in-process run too (domain 73).
add_test(NAME dds.lockstep_identical_dynamic_base
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_lockstep_identical.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 73
          ${CMAKE_CURRENT_BINARY_DIR}/work/lockstep_identical_dynamic_base dynamic_base.yaml)
set_tests_properties(dds.lockstep_identical_dynamic_base PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu)

# A controller model wrong by 20 % (tool.controller_model): the tool participant builds the same params as tandem-sim
# (domain 74).
add_test(NAME dds.lockstep_identical_model_error
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_lockstep_identical.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 74
          ${CMAKE_CURRENT_BINARY_DIR}/work/lockstep_identical_model_error paper_model_error.yaml)
set_tests_properties(dds.lockstep_identical_model_error PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu)

# Real-time faults: the cable simulator killed (the tool flies on its catenary estimate, alarm), the ground station
# killed and restarted (it rejoins), domains 71-72. Label timing too: which alarms a run raises depends on every
# participant keeping its 1 kHz deadline, which a sanitized build cannot (tests/sanitizers/run.sh leaves them out).
set(_rt_faults cable 71 gs 72)
foreach(i RANGE 0 2 2)
  math(EXPR j "${i} + 1")
  list(GET _rt_faults ${i} victim)
  list(GET _rt_faults ${j} domain)
  add_test(NAME dds.realtime_kill_${victim}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_realtime_faults.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/realtime_kill_${victim} ${victim})
  set_tests_properties(dds.realtime_kill_${victim} PROPERTIES LABELS "dds;timing" TIMEOUT 120 RESOURCE_LOCK tandem_dds_cpu)
endforeach()

# The same real-time behaviour in 3-D (paper3d.yaml), domains 206-208: a run through deploy/launch.sh completes with
# the deadline statistics of every participant and a typed waypoint flown (realtime3d); the cable simulator killed
# (the tool flies on its catenary estimate, ALARM naming CableState3), the ground station killed and restarted
# (it rejoins): test_realtime_faults.sh with the 3-D scenario. Label timing, as the planar ones.
tandem_dds_script_tests(120 realtime3d 206)
set_tests_properties(dds.realtime3d PROPERTIES LABELS "dds;timing")
set(_rt_faults3d cable 207 gs 208)
foreach(i RANGE 0 2 2)
  math(EXPR j "${i} + 1")
  list(GET _rt_faults3d ${i} victim)
  list(GET _rt_faults3d ${j} domain)
  add_test(NAME dds.realtime3d_kill_${victim}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_realtime_faults.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/realtime3d_kill_${victim} ${victim} paper3d.yaml)
  set_tests_properties(dds.realtime3d_kill_${victim} PROPERTIES LABELS "dds;timing" TIMEOUT 120 RESOURCE_LOCK tandem_dds_cpu)
endforeach()
# A participant stalled 40 ms every half second in a real-time run (test_realtime_stalls.sh): the tool in the plane
# (domain 209) and the cable simulator in 3-D (domain 210), the two that lost the tool before the real-time
# inputs were time-aligned and carried on.
add_test(NAME dds.realtime_stalls COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_realtime_stalls.sh ${TANDEM_DDS_TEST_BIN}
         ${PROJECT_SOURCE_DIR} 209 ${CMAKE_CURRENT_BINARY_DIR}/work/realtime_stalls tool-uav paper.yaml)
add_test(NAME dds.realtime3d_stalls COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_realtime_stalls.sh ${TANDEM_DDS_TEST_BIN}
         ${PROJECT_SOURCE_DIR} 210 ${CMAKE_CURRENT_BINARY_DIR}/work/realtime3d_stalls cable-sim paper3d.yaml)
set_tests_properties(dds.realtime_stalls dds.realtime3d_stalls PROPERTIES LABELS "dds;timing" TIMEOUT 120
                     RESOURCE_LOCK tandem_dds_cpu)

# Run folders and outputs: a full disk under a distributed run (domain 80, needs root: else skipped), two launches
# on one folder (domains 81 and 82).
add_test(NAME dds.full_disk_gs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_full_disk_gs.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 80
          ${CMAKE_CURRENT_BINARY_DIR}/work/full_disk_gs)
add_test(NAME dds.two_launches
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_two_launches.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 81
          ${CMAKE_CURRENT_BINARY_DIR}/work/two_launches)
set_tests_properties(dds.full_disk_gs dds.two_launches PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu
  SKIP_RETURN_CODE 77)

# Pure parts of the DDS layer (conversions, validators, step ring, command parser): no processes.
add_executable(tandem_dds_unit_tests test_dds_units.cpp test_convert3d.cpp test_record3_wire.cpp test_validate_fuzz.cpp
  test_command_log.cpp test_teardown_guard.cpp ${PROJECT_SOURCE_DIR}/ground_station/src/commands.cpp)
target_include_directories(tandem_dds_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/ground_station/src)
target_compile_definitions(tandem_dds_unit_tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tandem_dds_unit_tests PRIVATE tandem_dds tandem_app tandem_sim tandem_station_logic GTest::gtest_main)
gtest_discover_tests(tandem_dds_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)

# The topic manifest (tandem/dds/topics.hpp) against policy.conf, the live channels, the schemas and the station's
# stream names: no processes.
add_executable(tandem_topic_manifest_tests test_topic_manifest.cpp)
target_compile_definitions(tandem_topic_manifest_tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tandem_topic_manifest_tests PRIVATE tandem_dds tandem_io tandem_station_logic GTest::gtest_main)
gtest_discover_tests(tandem_topic_manifest_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)

# The ground station's operator input without DDS (parser, bounded line reader, the command port on a socket).
# The stepping shell on an in-memory transport (no participant): also run under ThreadSanitizer (label shell;
# one label only: CMake 3.25's gtest_discover_tests flattens a list, "unit;shell" gave LABELS unit and no shell).
# The participants' steps (*_step.hpp, header-only, in the process folders) against tandem-sim's runner, planar and
# 3-D (test_stepping_steps.cpp), and in real time with the inputs their nodes declare (test_stepping_realtime.cpp).
add_executable(tandem_stepping_shell_tests test_stepping_shell.cpp test_stepping_steps.cpp test_stepping_realtime.cpp)
target_include_directories(tandem_stepping_shell_tests PRIVATE ${PROJECT_SOURCE_DIR}/tool_uav/src
                           ${PROJECT_SOURCE_DIR}/base_uav/src ${PROJECT_SOURCE_DIR}/cable_sim/src)
target_link_libraries(tandem_stepping_shell_tests PRIVATE tandem_dds tandem_sim tandem_io GTest::gtest_main)
target_compile_definitions(tandem_stepping_shell_tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tandem_stepping_shell_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS shell)

add_executable(tandem_command_input_tests test_command_input.cpp test_command_port_http.cpp ${PROJECT_SOURCE_DIR}/ground_station/src/commands.cpp
               ${PROJECT_SOURCE_DIR}/ground_station/src/command_server.cpp)
target_include_directories(tandem_command_input_tests PRIVATE ${PROJECT_SOURCE_DIR}/ground_station/src)
target_link_libraries(tandem_command_input_tests PRIVATE tandem_core Boost::headers GTest::gtest_main)
gtest_discover_tests(tandem_command_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The distributed 3-D lockstep run equals tandem-sim's, SF and EHGO on paper3d, EHGO on the dynamic 3-D base
# (domains 75, 76, 78).
foreach(case "paper3d_sf;paper3d.yaml;sf;75" "paper3d_ehgo;paper3d.yaml;ehgo;76" "dynamic_base3d;dynamic_base3d.yaml;ehgo;78")
  list(GET case 0 name)
  list(GET case 1 file)
  list(GET case 2 controller)
  list(GET case 3 domain)
  add_test(NAME dds.lockstep_identical_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_lockstep_identical.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/lockstep_identical_${name} ${file} ${controller})
  set_tests_properties(dds.lockstep_identical_${name} PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu)
endforeach()

# Operator commands during a 3-D run: refused with a reason, the run completing (domain 79).
add_test(NAME dds.commands3d
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_commands3d.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 79
          ${CMAKE_CURRENT_BINARY_DIR}/work/commands3d)
set_tests_properties(dds.commands3d PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu)

# The in-process and distributed runners refuse the same bad scenarios, exit 2, naming the same key (domain 85:
# used only if a participant wrongly accepted one).
add_test(NAME dds.scenario_parity
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_scenario_parity.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 85
          ${CMAKE_CURRENT_BINARY_DIR}/work/scenario_parity)
set_tests_properties(dds.scenario_parity PROPERTIES LABELS dds TIMEOUT 300 RESOURCE_LOCK tandem_dds_cpu)

# Commands beyond the shared limits refused at the ground station, the run completing (domain 86).
add_test(NAME dds.command_limits
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_command_limits.sh ${TANDEM_DDS_TEST_BIN} ${PROJECT_SOURCE_DIR} 86
          ${CMAKE_CURRENT_BINARY_DIR}/work/command_limits)
set_tests_properties(dds.command_limits PROPERTIES LABELS dds TIMEOUT 150 RESOURCE_LOCK tandem_dds_cpu)

# Processes, run control and the launcher (domains 90-96; the shared-memory test uses 93 and 94):
#   second_gs           a second ground station on a domain with a lockstep run going: exit 2, the run unharmed
#   launch_twice        two whole launch.sh on one domain: the second refuses, the first equals tandem-sim
#   log_dir_readonly    --log-dir / --out on a read-only folder: exit 2 naming the folder and the OS error
#   launch_shm_kill     a participant SIGKILLed: launch.sh removes its run's /dev/shm files, nobody else's
#   launch_pipe         launch.sh | head -1: the run completes, status 0, /dev/shm clean
#   launch_startup_fail a participant exiting at start-up: reported at once with its status and last line
# Launcher checks without DDS traffic (domains 173-179): the configuration checked once before anything starts.
tandem_dds_script_tests(120
  launch_config 173)
# Two launches on one domain differing only in --controller, together and one after the other (domain 174).
tandem_dds_script_tests(400
  launch_controllers 174)
set_tests_properties(dds.launch_controllers PROPERTIES LABELS "dds;second_launch")
tandem_dds_script_tests(180 SKIP_RETURN_CODE 77
  second_gs 90
  launch_twice 91
  log_dir_readonly 92
  launch_shm_kill 93
  launch_pipe 95
  launch_startup_fail 96)
# A second launch on the domain of a running lockstep run (label second_launch, left out of the sanitized suite):
# under ASan, after the second launch's participants have come and gone, the first run's SCHED_FIFO writers were
# seen spending their CPU in Fast DDS 2.9's heartbeats (one still looping in StatefulWriter::
# add_gaps_for_holes_in_history_ after its run), and the run fell to 30-90 steps/s until its test's timeout
# (docs/ARCHITECTURE.md, "Tests"). The Release suite runs both.
set_tests_properties(dds.second_gs dds.launch_twice PROPERTIES LABELS "dds;second_launch")
# Issue #20's validity items (domains 180-189): file_size_limit_gs (180) a file-size limit stops the distributed run
# as a full disk does; state_refusal (181) a state the validator refuses stops the in-process and the distributed run
# alike; scenario_ranges (182) values the scenario check refuses by their key in every program that loads the scenario.
tandem_dds_script_tests(180
  file_size_limit_gs 180
  state_refusal 181
  scenario_ranges 182)

# A 3-D scenario in real time, where it runs today: the participants written once over the dimension accept it and
# wait on the 3-D topics (domain 183).
tandem_dds_script_tests(60 realtime3d_nodes 183)

# 3-D trajectory commands from a commands file (domains 187-188): a waypoint with a yaw acknowledged and flown to
# (waypoint3d); a waypoint beyond L* refused by the tool's 3-D guard with its reason, a bad yaw and a z disturbance
# beyond the cable's length refused by the station, the run equal to tandem-sim's (waypoint3d_refused).
tandem_dds_script_tests(180
  waypoint3d 187
  waypoint3d_refused 188)

# 3-D disturbance commands from a commands file (domain 230): 'disturb z sin ...' and 'disturb x off ...'
# acknowledged by the base and flown from max(their start, the step it applied them) (the blend, the new sinusoid,
# off), a z step beyond the cable's length refused by the station; the run is tandem-sim's up to the first switch.
# The dynamic 3-D base (231): 'disturb z step 5 3' acknowledged and flown as the scenario key would be (the force
# switches at once): the records are tandem-sim's with that key in the file, byte for byte; a push beyond M g refused.
tandem_dds_script_tests(180 disturb3d 230 disturb3d_dynamic 231)

# The plan the tool flies, from its plan topic (domains 216-217): the station's summary.json "plans" and run.mcap's
# desired path are the tool's plans from the steps it applied the commands (a waypoint; in 3-D a hold after it).
tandem_dds_script_tests(120
  tool_plan 216
  tool_plan3d 217)
