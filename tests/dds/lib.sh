# Shared helpers of the multiprocess DDS tests (sourced). Every test gets: BIN (binaries), SRC (repository),
# DOMAIN (its own DDS domain id), WORK (a fresh folder). Processes started with `spawn` are stopped on exit.
# Synchronisation is on process exit and on log lines / files, each with a timeout: never on sleeps.
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; DOMAIN=${3:?domain}; WORK=${4:?work dir}
rm -rf "$WORK"; mkdir -p "$WORK"
PAPER="$SRC/deploy/scenarios/paper.yaml"
SPAWNED=()

fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "PASS: $*"; exit 0; }
# The sanitized run (tests/sanitizers/run.sh) sets TANDEM_TEST_TIME_FACTOR: its participants are several times
# slower, so the timeouts that depend on their speed are TIME_FACTOR times longer there (1 elsewhere).
TIME_FACTOR=${TANDEM_TEST_TIME_FACTOR:-1}
[[ $TIME_FACTOR =~ ^[1-9][0-9]?$ ]] || fail "TANDEM_TEST_TIME_FACTOR = '$TIME_FACTOR': must be an integer 1..99"

# A test that passes keeps its logs, summaries and small artefacts (the page's screenshot), not its recordings:
# the files over 1 MiB (run.mcap, the CSV files of long runs, generated oversized inputs) go. One pass of the suite
# records ~6 GB, and CI runs it twice (Release, ASan). A failing test keeps everything; so does every test with
# TANDEM_KEEP_TEST_OUTPUT=1.
cleanup() {
  local status=$?
  for p in "${SPAWNED[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${SPAWNED[@]}"; do wait "$p" 2>/dev/null; done
  if [ "$status" -eq 0 ] && [ -z "${TANDEM_KEEP_TEST_OUTPUT:-}" ]; then
    find "$WORK" -type f -size +1M -delete 2>/dev/null
  fi
  return 0
}
trap cleanup EXIT

# spawn NAME CMD...: runs CMD in the background, output in $WORK/NAME.out; sets LAST_PID.
spawn() {
  local name=$1; shift
  "$@" >"$WORK/$name.out" 2>&1 &
  LAST_PID=$!
  SPAWNED+=("$LAST_PID")
}

# wait_for_line FILE REGEX TIMEOUT_S: polls FILE (a log being written) until REGEX matches.
wait_for_line() {
  local file=$1 re=$2 timeout=$3 end=$((SECONDS + $3))
  while [ $SECONDS -lt $end ]; do
    grep -Eq -- "$re" "$file" 2>/dev/null && return 0
    sleep 0.05  # poll period of the log check, not a synchronisation point
  done
  echo "timed out after ${timeout}s waiting for /$re/ in $file" >&2
  return 1
}

# wait_pid PID TIMEOUT_S: waits for the process to exit, returns its status (124 on timeout, after killing it).
wait_pid() {
  local pid=$1 end=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null; do
    if [ $SECONDS -ge $end ]; then
      kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; return 124
    fi
    sleep 0.05  # poll period
  done
  wait "$pid"
}

# TOLERANT: the lease and peer timeout of every participant of a test (node_cmd, and the tests' launch.sh
# commands): 4 s and 8 s (times TIME_FACTOR), so that a stall of a second or two of a shared machine (seen on
# CI's virtual machines: every participant of a run silent for > 1 s at once) cannot end a run whose test is
# not about failure detection. The tests that time detection (test_kill.sh, test_launch_shm_kill.sh,
# test_realtime_faults.sh) set DETECTION_TIMING=1 before sourcing this and keep the defaults: 1 s lease,
# 2 s peer timeout (times TIME_FACTOR).
if [ -n "${DETECTION_TIMING:-}" ]; then
  TOLERANT=(); [ "$TIME_FACTOR" = 1 ] || TOLERANT=(--peer-timeout-s $((2 * TIME_FACTOR)))
else
  TOLERANT=(--lease-s $((4 * TIME_FACTOR)) --peer-timeout-s $((8 * TIME_FACTOR)))
fi

# node NAME [args]: one of the four executables on this test's domain, with the test's TOLERANT timing, placed on
# the CPUs as deploy/launch.sh places them in lockstep (docs/ARCHITECTURE.md, "Placement and scheduling"): base,
# tool and cable on the last CPU, the ground station on the others: the tests run what users run. Unplaced on two
# cores, the three SCHED_FIFO participants can starve the ground station (docs/ARCHITECTURE.md, "Placement and
# scheduling"). Real-time runs are not placed, as in launch.sh.
node_cmd() {
  local n=$1 cpus=() ncpu
  shift
  ncpu=$(nproc 2>/dev/null || echo 1)
  if [ "$ncpu" -ge 2 ] && command -v taskset >/dev/null && [[ " $* " != *" realtime "* ]]; then
    if [ "$n" = tandem-ground-station ]; then cpus=(taskset -c "0-$((ncpu - 2))"); else cpus=(taskset -c $((ncpu - 1))); fi
  fi
  echo "${cpus[@]}" "$BIN/$n" --domain "$DOMAIN" --log-dir "$WORK/logs" "${TOLERANT[@]}" "$@"
}

# scenario_with_duration DURATION_S OUT: $PAPER with its top-level duration_s (the run's length) set to
# DURATION_S, everything else (its name too) unchanged; fails the test unless exactly that one line changed.
scenario_with_duration() {
  local d=$1 out=$2
  sed "s/^duration_s: .*/duration_s: $d/" "$PAPER" >"$out" || fail "cannot write $out"
  [ "$(diff "$PAPER" "$out" | grep -c '^>')" = 1 ] && grep -qx "duration_s: $d" "$out" ||
    fail "$PAPER: no single top-level duration_s line to change"
}

# shm_files_of PID...: the /dev/shm files these processes hold open or mapped (Fast DDS segments, their "_el"
# lock files, port segments and semaphores), one a line.
shm_files_of() {
  local p fds=() maps=()
  for p in "$@"; do [ -d "/proc/$p" ] && fds+=("/proc/$p/fd") && maps+=("/proc/$p/maps"); done
  [ ${#fds[@]} -gt 0 ] || return 0
  { find "${fds[@]}" -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null
    awk '$6 ~ /^\/dev\/shm\// {print $6}' "${maps[@]}" 2>/dev/null; } | sort -u
}

# domain_port_files DOMAIN: Fast DDS port files in /dev/shm of DOMAIN (ports 7400 + 250 * DOMAIN + 0..249).
domain_port_files() {
  local lo=$((7400 + 250 * $1)) f n
  for f in /dev/shm/fastrtps_port* /dev/shm/sem.fastrtps_port*; do
    [ -e "$f" ] || continue
    n=${f##*fastrtps_port}; n=${n%%[!0-9]*}
    [ -n "$n" ] && [ "$n" -ge "$lo" ] && [ "$n" -lt $((lo + 250)) ] && echo "$f"
  done
}

# held_shm: every /dev/shm file some live process on this host holds open or mapped, one a line.
held_shm() {
  { find /proc/[0-9]*/fd -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null
    awk '$6 ~ /^\/dev\/shm\// {print $6}' /proc/[0-9]*/maps 2>/dev/null; } | sort -u
}

# shm_group FILE: the segment a /dev/shm file belongs to (its lock files "_el"/"_sl" and semaphore
# sem.<segment>_mutex with it).
shm_group() { local b=${1#/dev/shm/}; b=${b#sem.}; b=${b%_mutex}; b=${b%_el}; b=${b%_sl}; echo "$b"; }

# clear_stale_domain_files DOMAIN: removes the port files of this test's own DOMAIN whose group no live process
# holds (left by an earlier, failed run of this very test), so that they are not taken for this run's.
clear_stale_domain_files() {
  local held f
  held=$(held_shm | while read -r f; do shm_group "$f"; done | sort -u)
  while read -r f; do
    [ -n "$f" ] && ! grep -qx -- "$(shm_group "$f")" <<<"$held" && rm -f -- "$f"
  done < <(domain_port_files "$1")
}
