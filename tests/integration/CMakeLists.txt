# In-process closed loop and tool-level tests.
file(GLOB TANDEM_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(TANDEM_INTEGRATION_TESTS)
  add_executable(tandem_integration_tests ${TANDEM_INTEGRATION_TESTS})
  target_link_libraries(tandem_integration_tests PRIVATE tandem_core tandem_io tandem_sim nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(tandem_integration_tests PRIVATE
    TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANDEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(tandem_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# Run folders and outputs (shell tests of the executables; no DDS, no shared resources).
# A full disk: a 3 MB tmpfs in a private mount namespace (needs root; else skipped).
add_test(NAME integration.full_disk_sim
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_full_disk.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/full_disk_sim)
# A file-size limit (ulimit -f): tandem-sim names the file and 'File too large', exits 1, summary.json says why.
add_test(NAME integration.file_size_limit_sim
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_file_size_limit.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/file_size_limit_sim)
set_tests_properties(integration.file_size_limit_sim PROPERTIES LABELS integration TIMEOUT 120)
# The output path never reaches a shell or unquoted into the gnuplot script.
add_test(NAME integration.plot_paths
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_paths.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/plot_paths)
# tandem-sim's run folder: refused when used or in use, --overwrite, unique default.
add_test(NAME integration.sim_folder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_folder.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/sim_folder)
# deploy/launch.sh's run folder with stand-in participants.
add_test(NAME integration.launch_folder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_folder.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/launch_folder)
# deploy/bootstrap.sh run builds only the programs a run starts (its commands are stand-ins: nothing is built).
add_test(NAME integration.bootstrap_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bootstrap_run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/bootstrap_run)
set_tests_properties(integration.full_disk_sim integration.plot_paths integration.sim_folder integration.launch_folder
  integration.bootstrap_run
  PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)
