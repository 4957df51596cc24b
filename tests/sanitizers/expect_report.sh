#!/bin/sh
# expect_report.sh REGEX CMD...: the canary test (tests/sanitizers/CMakeLists.txt). Runs CMD with every sanitizer's
# reports on its stderr, whatever log_path the run's options name (a later option overrides an earlier one), and
# passes only if CMD failed (a sanitizer ends the process with an error) and its output holds REGEX (the
# sanitizer's own words for that error), and the canary never said it went on after undefined behaviour.
regex=$1
shift
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:log_path=stderr"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-}:log_path=stderr"
export LSAN_OPTIONS="${LSAN_OPTIONS:-}:log_path=stderr"
export TSAN_OPTIONS="${TSAN_OPTIONS:-}:log_path=stderr"
out=$("$@" 2>&1)
status=$?
printf '%s\n' "$out"
if [ "$status" -eq 0 ]; then
  echo "FAIL: $* exited 0: no sanitizer stopped it"
  exit 1
fi
if printf '%s\n' "$out" | grep -q "continued after undefined behaviour"; then
  echo "FAIL: $* went on after undefined behaviour (status $status): -fno-sanitize-recover is not in force"
  exit 1
fi
if ! printf '%s\n' "$out" | grep -Eq "$regex"; then
  echo "FAIL: $* exited $status without the report '$regex'"
  exit 1
fi
echo "PASS: $* exited $status with the report '$regex'"
