# Sanitizer builds (docs/ARCHITECTURE.md, "Tests"): TANDEM_SANITIZE=address,undefined or thread instruments every
# target of the project, compile and link, at -O1 (-g for the reports' lines). -O1 is the sanitizers' own advice
# and halves the compile time of -O3 here (a unit test file with ASan+UBSan: 53 s of CPU against 111 s), which is
# what makes the sanitized builds fit beside the Release one in CI; it comes after the build type's -O3, so it wins,
# and the build type's -DNDEBUG stays. No floating-point result depends on it (no -ffast-math, and the x86-64
# baseline has no FMA to contract into), and the tests compare runs of the same build.
# Undefined behaviour aborts at its first report (-fno-sanitize-recover=undefined), so that it fails the test that
# met it instead of printing a line a passing test ignores. Fast DDS and the other system libraries stay
# uninstrumented (Debian's packages): AddressSanitizer still sees their heap, ThreadSanitizer does not see them.
set(TANDEM_SANITIZE "" CACHE STRING
    "Sanitizers for the project's targets: empty, address, undefined, address,undefined or thread")
if(TANDEM_SANITIZE)
  set(_tandem_sanitizers_ok "address" "undefined" "address,undefined" "undefined,address" "thread")
  if(NOT TANDEM_SANITIZE IN_LIST _tandem_sanitizers_ok)
    message(FATAL_ERROR "TANDEM_SANITIZE = '${TANDEM_SANITIZE}': must be empty, address, undefined, "
                        "address,undefined or thread (ThreadSanitizer does not combine with the others)")
  endif()
  set(_tandem_sanitize_flags -fsanitize=${TANDEM_SANITIZE} -fno-omit-frame-pointer -g)
  if(TANDEM_SANITIZE MATCHES "undefined")
    list(APPEND _tandem_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(-O1 ${_tandem_sanitize_flags})
  add_link_options(${_tandem_sanitize_flags})
  message(STATUS "Tandem: sanitizers ${TANDEM_SANITIZE} (-O1 ${_tandem_sanitize_flags})")
endif()
