# tandem-sweep: its pure parts (tandem_sweep_logic) by unit tests, the executable by script tests.
add_executable(tandem_sweep_tests test_key_path.cpp test_spec.cpp test_draws.cpp test_plan.cpp test_shard_results.cpp
                                  test_evaluate.cpp test_plots.cpp test_sampled_limit.cpp)
target_link_libraries(tandem_sweep_tests PRIVATE tandem_sweep_logic GTest::gtest_main)
target_compile_definitions(tandem_sweep_tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tandem_sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The executable: determinism across --jobs and shards, GNU parallel, Ctrl-C and --resume, refusals, and its runs
# against tandem-sim's, a 3-D study (3d). No DDS: they run beside the unit tests.
foreach(t determinism parallel interrupt refusals reference folders 3d)
  add_test(NAME sweep.${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_${t}.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${t})
  set_tests_properties(sweep.${t} PROPERTIES LABELS "integration;sweep" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
