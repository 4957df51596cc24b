# Sourced (bash): sanitizer_env REPORT_DIR exports the options of the sanitized test runs (tests/sanitizers/run.sh;
# docs/ARCHITECTURE.md, "Tests"). Every process of the run inherits them: the test executables, and the
# participants, launch.sh and the tools that the multiprocess tests start from the sanitized tree's bin/.
# ASan, UBSan and LSan write each report to REPORT_DIR/<tool>.<pid> (a participant's report cannot hide in a log a
# test ignores; run.sh fails the run if any is there); TSan reports go to the test's own output.
# The suppression files silence only reports inside Fast DDS and the system libraries, each entry explained there.
sanitizer_env() {
  local dir=$1 sup
  sup=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  mkdir -p "$dir"
  # halt_on_error: the first memory error ends the process. check_initialization_order/strict_init_order: static
  # initialisers reading another file's globals. detect_leaks: LeakSanitizer at exit (participants exit through
  # their SIGTERM/SIGINT handler, so their leaks are checked too).
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:print_suppressions=0:suppressions=$sup/asan.supp:log_path=$dir/asan"
  export LSAN_OPTIONS="print_suppressions=0:suppressions=$sup/lsan.supp"
  # -fno-sanitize-recover=undefined already aborts at the first report; halt_on_error says so to the runtime too.
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:print_suppressions=0:suppressions=$sup/ubsan.supp:log_path=$dir/ubsan"
  # halt_on_error=0: every race is reported; a test with one exits 66 at its end (TSan's exitcode) and fails.
  export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1:print_suppressions=0:suppressions=$sup/tsan.supp"
}
