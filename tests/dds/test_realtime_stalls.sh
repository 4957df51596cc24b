#!/usr/bin/env bash
# A real-time run whose participant VICTIM is stopped (SIGSTOP) for 40 ms every half second, as a loaded machine
# stalls a process (args: BIN SRC DOMAIN WORK VICTIM SCENARIO): the others step on with its latest sample, a
# vehicle's carried on at its velocity, and the victim, caught up, steps with its peers' samples of its own steps.
# The run completes and the tool tracks as in an unstalled run: max error < 0.1 m (unstalled: 0.023 m for
# paper.yaml and paper3d.yaml). With the latest sample taken as it came, a stalled tool in the plane reached 0.57 m
# and a stalled tool or cable simulator in 3-D lost the tool (10.8 m, 16.6 m): a stale end of the 1e5 N/m cable
# jumped by the tool's travel in the stall. 40 ms stays under the 50 ms stale margin: the streams are late, not
# stopped. Stream alarms are printed, not failed on: a machine stall on top of the test's can pass the margin.
source "$(dirname "$0")/lib.sh"
VICTIM=${5:?victim: tool-uav, cable-sim or base-uav}
SCENARIO="$SRC/deploy/scenarios/${6:?scenario file}"
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$SCENARIO" --mode realtime --domain "$DOMAIN" \
  "${TOLERANT[@]}" --out "$WORK/run" --live-port 0 --no-pin
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "^running " 30 || fail "run did not start: $(tail "$WORK/launch.out")"
victim=$(pgrep -f "tandem-$VICTIM .*--domain $DOMAIN( |\$)" | head -1)
[ -n "$victim" ] || fail "no tandem-$VICTIM on domain $DOMAIN"
python3 - "$victim" >"$WORK/stalls.txt" <<'PY' &
import os, signal, sys, time
pid, stalls = int(sys.argv[1]), []
try:
    while True:
        t0 = time.monotonic(); os.kill(pid, signal.SIGSTOP)
        time.sleep(0.040); os.kill(pid, signal.SIGCONT); stalls.append(time.monotonic() - t0)
        time.sleep(0.5)
except ProcessLookupError:
    pass
print("%d stalls, mean %.1f ms, longest %.1f ms" % (len(stalls), 1e3 * sum(stalls) / max(1, len(stalls)), 1e3 * max(stalls or [0])))
PY
staller=$!
wait_pid "$launch" 90; status=$?
wait "$staller"
echo "tandem-$VICTIM: $(cat "$WORK/stalls.txt")"
[ -f "$WORK/run/summary.json" ] || fail "no summary (launch.sh exited $status): $(tail -20 "$WORK/launch.out")"
python3 - "$WORK/run" "$status" <<'PY' || fail "run check failed (above)"
import json, sys
s = json.load(open(f"{sys.argv[1]}/summary.json"))
assert s["completed"], f"run not completed (launch.sh {sys.argv[2]}): {s['error']}"
for a in s["alarms"]:
    print("alarm (a machine stall past the margin):", a)
c = next(iter(s["controllers"].values()))
print(f"max error {c['max_error_m']:.4f} m, rms {c['rms_error_m']:.4f} m, final {c['final_error_m']:.4f} m over {c['steps']} steps")
assert c["max_error_m"] < 0.1, f"max error {c['max_error_m']} m: the stalls threw the tool off its path"
PY
pass "real time with tandem-$VICTIM stalled 40 ms every 0.5 s: completed, the tool on its path"
