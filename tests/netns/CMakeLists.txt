# Deployment tests: profiles, security material, the multi-host launcher, across network namespaces.
# The namespace tests need root (ip netns, nftables); without it they report "skipped" (exit 77).
# Each test names its namespaces and DDS domain after its PID, so they may run in parallel.
add_subdirectory(probe)

set(_netns_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME deploy_material COMMAND ${_netns_dir}/test_material.sh $<TARGET_FILE:tandem-netns-probe>)
# Every test here starts DDS participants: all take the CPU lock of the multiprocess tests (tests/dds), so that
# ctest -j runs them one at a time, beside the unit tests only; participants at SCHED_FIFO from two tests at once
# starve each other's ground station and lease timers.
set_tests_properties(deploy_material PROPERTIES LABELS "deploy" TIMEOUT 120 RESOURCE_LOCK tandem_dds_cpu)

foreach(_t profiles security launcher)
  add_test(NAME netns_${_t} COMMAND ${_netns_dir}/test_${_t}.sh $<TARGET_FILE:tandem-netns-probe>)
  set_tests_properties(netns_${_t} PROPERTIES LABELS "deploy;netns" SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK tandem_dds_cpu)
endforeach()

# The paper's scenario across namespaces with the real executables: plain, 5 % loss, secure.
set(_paper ${_netns_dir}/test_paper_netns.sh --bin ${CMAKE_BINARY_DIR}/bin)
add_test(NAME netns_paper_lockstep COMMAND ${_paper})
add_test(NAME netns_paper_lockstep_loss5 COMMAND ${_paper} --loss 5 --max-wall 90)
add_test(NAME netns_paper_lockstep_secure COMMAND ${_paper} --secure --intruders)
add_test(NAME netns_paper_lockstep_discovery_server COMMAND ${_paper} --profile discovery_server)
# Four real participants (three at SCHED_FIFO) fill the two cores: these share the CPU lock of the multiprocess
# DDS tests (tests/dds), so that ctest -j never runs them beside each other or beside those (run beside other
# load, the ground station falls behind and, under loss, the run stalls: tests/netns/lib.sh).
set_tests_properties(netns_paper_lockstep netns_paper_lockstep_loss5 netns_paper_lockstep_secure
                     netns_paper_lockstep_discovery_server
                     PROPERTIES LABELS "deploy;netns;dds" SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK tandem_dds_cpu)
