# Sanitizer builds (docs/ARCHITECTURE.md, "Tests"): TANDEM_SANITIZE=address,undefined or thread instruments every
# target of the project, compile and link, keeping the build type's optimisation (-g for the reports' lines).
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
  add_compile_options(${_tandem_sanitize_flags})
  add_link_options(${_tandem_sanitize_flags})
  message(STATUS "Tandem: sanitizers ${TANDEM_SANITIZE} (${_tandem_sanitize_flags})")
endif()
