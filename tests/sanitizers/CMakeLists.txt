# The sanitizer runs' own parts (tests/sanitizers/run.sh; docs/ARCHITECTURE.md, "Tests"). Nothing here in a
# build without TANDEM_SANITIZE.
if(NOT TANDEM_SANITIZE)
  return()
endif()

# The processes that load Fast DDS get AddressSanitizer defaults of their own: one report inside libfastrtps that
# the runtime cannot suppress by location (fastdds_asan_defaults.cpp says which and why). INTERFACE_SOURCES reach
# every executable that links fastrtps, directly or through tandem_dds.
if(TANDEM_SANITIZE MATCHES "address" AND TARGET fastrtps)
  target_sources(fastrtps INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_asan_defaults.cpp)
endif()

# Canaries: each commits one error its sanitizer must report (to stderr, whatever log_path the run's options
# name), so that a sanitized suite that reports nothing is known to have been watching.
add_executable(tandem-sanitizer-canary canary.cpp)
# tandem_sanitizer_canary(NAME MODE PASS_REGEX): runs the canary in MODE; passes only when the report is seen and
# the canary did not exit 0 (WILL_FAIL would accept any failure; the regex names the sanitizer's own words).
function(tandem_sanitizer_canary name mode pass)
  add_test(NAME sanitizers.${name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/expect_report.sh "${pass}" $<TARGET_FILE:tandem-sanitizer-canary> ${mode})
  set_tests_properties(sanitizers.${name} PROPERTIES LABELS sanitizers TIMEOUT 60)
endfunction()
if(TANDEM_SANITIZE MATCHES "address")
  tandem_sanitizer_canary(asan_heap_overflow heap-overflow "ERROR: AddressSanitizer: heap-buffer-overflow")
  tandem_sanitizer_canary(asan_use_after_free use-after-free "ERROR: AddressSanitizer: heap-use-after-free")
  tandem_sanitizer_canary(lsan_leak leak "ERROR: LeakSanitizer: detected memory leaks")
endif()
if(TANDEM_SANITIZE MATCHES "undefined")
  tandem_sanitizer_canary(ubsan_signed_overflow ub "runtime error: signed integer overflow")
endif()
if(TANDEM_SANITIZE STREQUAL "thread")
  tandem_sanitizer_canary(tsan_data_race race "WARNING: ThreadSanitizer: data race")
endif()

# The ThreadSanitizer run builds only what it runs (target tandem_tsan_tests): the stepping shell's tests (label
# shell, tests/dds/) and the canary. The rest of the suite runs Fast DDS, uninstrumented here, which ThreadSanitizer
# cannot see into.
if(TANDEM_SANITIZE STREQUAL "thread")
  add_custom_target(tandem_tsan_tests)
  add_dependencies(tandem_tsan_tests tandem-sanitizer-canary)
  if(TANDEM_BUILD_DDS)
    add_dependencies(tandem_tsan_tests tandem_stepping_shell_tests)
  endif()
endif()
