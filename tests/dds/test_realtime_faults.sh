#!/usr/bin/env bash
# Real-time faults (args: BIN SRC DOMAIN WORK VICTIM [SCENARIO], VICTIM cable or gs), SCENARIO a file of
# deploy/scenarios (paper.yaml, the default, or paper3d.yaml: the same faults in 3-D, the streams named by their
# 3-D types), at 1 kHz:
#   cable: the cable simulator is SIGKILLed mid-run. The tool keeps flying on its catenary estimate (its plant
#          holds the quasi-static catenary force: sigma = (T - T^c)/M is exactly zero from then on) within the
#          real-time error bound; the ground station raises an alarm naming tandem-cable-sim within 2 s, goes on
#          recording every step to the end (tool.csv complete, the cable-force columns empty after the kill),
#          and exits 1 (completed with alarms) while base and tool exit 0.
#   gs:    the ground station is SIGKILLed mid-run. The others keep flying; a ground station started again on
#          the same run folder rejoins the run, appends to the CSVs it left, records to the end and exits 0;
#          its summary covers every row on disk.
DETECTION_TIMING=1  # times failure detection: the default lease and peer timeout (lib.sh, TOLERANT)
source "$(dirname "$0")/lib.sh"
VICTIM=${5:?victim: cable or gs}
SCENARIO="$SRC/deploy/scenarios/${6:-paper.yaml}"
NAME=$(sed -n 's/^name: *//p' "$SCENARIO")
CABLE_TYPE=CableState; grep -qx "dimension: 3" "$SCENARIO" && CABLE_TYPE=CableState3
mkdir -p "$WORK/logs"
rt() { node_cmd "$@" --mode realtime --scenario "$SCENARIO"; }
declare -A PID
spawn cable $(rt tandem-cable-sim); PID[cable]=$LAST_PID
spawn base $(rt tandem-base-uav); PID[base]=$LAST_PID
spawn tool $(rt tandem-tool-uav); PID[tool]=$LAST_PID
spawn gs $(rt tandem-ground-station --out "$WORK/run" --no-stdin); PID[gs]=$LAST_PID
wait_for_line "$WORK/tool.out" "run [0-9-]+ started" 30 || fail "run did not start: $(tail -3 "$WORK/gs.out")"
# Kill once 2 s are on disk (the recorder writes blocks of 1000 rows): polled, bounded.
end=$((SECONDS + 30))
until [ "$(wc -l <"$WORK/run/tool.csv" 2>/dev/null || echo 0)" -gt 2000 ] || [ $SECONDS -ge $end ]; do sleep 0.01; done
[ $SECONDS -lt $end ] || fail "no 2000 rows on disk within 30 s"
kill -KILL "${PID[$VICTIM]}"
t_kill=$(date +%s%N)

if [ "$VICTIM" = cable ]; then
  wait_for_line "$WORK/gs.out" "ALARM at step [0-9]+: no $CABLE_TYPE from tandem-cable-sim" 5 || fail "no alarm: $(tail -3 "$WORK/gs.out")"
  alarm_ms=$(( ($(date +%s%N) - t_kill) / 1000000 ))
  [ "$alarm_ms" -le 2050 ] || fail "alarm raised $alarm_ms ms after the kill (want <= 2 s)"
  grep -q "the plant holds the catenary estimate" "$WORK/tool.out" || fail "the tool does not say it flies on the estimate"
  wait_pid "${PID[gs]}" 30; gs_status=$?
  wait_pid "${PID[tool]}" 10; tool_status=$?
  wait_pid "${PID[base]}" 10; base_status=$?
  [ $gs_status -eq 1 ] || fail "ground station exited $gs_status (want 1: completed with alarms): $(tail -3 "$WORK/gs.out")"
  [ $tool_status -eq 0 ] && [ $base_status -eq 0 ] || fail "tool exited $tool_status, base $base_status (want 0: they flew on)"
  python3 - "$WORK/run" <<'PY' || fail "run folder check failed"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["completed"] and not s["ok"], (s["completed"], s["ok"], s["error"])
alarms = [a for a in s["alarms"] if a["participant"] == "tandem-cable-sim"]
assert alarms and alarms[0]["cleared_at_step"] is None, s["alarms"]
k_alarm = alarms[0]["raised_at_step"]
rows = list(csv.DictReader(open(f"{d}/tool.csv")))
steps = [int(r["step"]) for r in rows]
assert steps == list(range(10000)), f"tool.csv: {len(steps)} rows, not steps 0..9999"
est = [i for i, r in enumerate(rows) if r["cable_fx_on_tool_n"] == ""]
assert est, "no row without the cable force"
first = est[0]
assert est == list(range(first, 10000)), "the cable force comes back after the kill"
assert 2000 <= first <= k_alarm, (first, k_alarm)
# The tool holds the last CableState for --stale-after-s (0.05 s = 50 steps), then flies on the catenary alone:
# the plant's force is the catenary the controller cancels, so sigma is exactly zero to the end.
k_est = 10000 - s["tool_on_catenary_estimate_steps"]
assert first + 50 <= k_est <= first + 60, (first, k_est)
sigma = [c for c in rows[0] if c.startswith("sigma_") and c.endswith("_true_mps2")]  # x, y (and z in 3-D)
assert len(sigma) >= 2, sigma
for r in rows[k_est:]:
    assert all(float(r[c]) == 0.0 for c in sigma), (r["step"], [r[c] for c in sigma])
assert any(float(r["sigma_x_true_mps2"]) != 0.0 for r in rows[:first]), "sigma zero before the kill too"
err = max(float(r["error_m"]) for r in rows)
assert err < 0.05, f"max tracking error {err} m"
cable_rows = sum(1 for _ in open(f"{d}/cable.csv")) - 1
assert cable_rows == first, (cable_rows, first)
print(f"cable lost after step {first - 1}; alarm at step {k_alarm}; the tool on its catenary estimate from step {k_est}; max error {err:.4f} m")
PY
  pass "cable simulator killed at 1 kHz: alarm after $alarm_ms ms; the tool flew on its catenary estimate to the end"
fi

# VICTIM = gs: the vehicles notice, keep flying, and a new ground station rejoins.
wait_for_line "$WORK/tool.out" "peer tandem-ground-station lost" 5 || fail "the tool did not notice the lost ground station"
kill -0 "${PID[tool]}" 2>/dev/null && kill -0 "${PID[base]}" 2>/dev/null && kill -0 "${PID[cable]}" 2>/dev/null ||
  fail "a participant stopped when the ground station was lost"
# Complete rows each file holds now (the files are flushed separately; a half-written last line is not counted).
rows_before=""
for f in tool base cable; do rows_before+="$(( $(wc -l <"$WORK/run/$f.csv") - 1 )) "; done
spawn gs2 $(rt tandem-ground-station --out "$WORK/run" --no-stdin); PID[gs2]=$LAST_PID
wait_for_line "$WORK/gs2.out" "^rejoining $NAME run [0-9-]+ at step [0-9]+" 10 || fail "no rejoin: $(tail -5 "$WORK/gs2.out")"
wait_pid "${PID[gs2]}" 30; gs_status=$?
for r in tool base cable; do wait_pid "${PID[$r]}" 10 || fail "$r exited $? (want 0): $(tail -2 "$WORK/$r.out")"; done
[ $gs_status -eq 0 ] || fail "restarted ground station exited $gs_status: $(tail -5 "$WORK/gs2.out")"
python3 - "$WORK/run" $rows_before <<'PY' || fail "run folder check failed"
import csv, json, sys
d = sys.argv[1]
on_disk = dict(zip(("tool", "base", "cable"), map(int, sys.argv[2:5])))
s = json.load(open(f"{d}/summary.json"))
assert s["ok"] and s["completed"], s["error"]
j = s["rejoined"]
assert j and j["rows_on_disk_before"] == on_disk["tool"], (j, on_disk)
for name in ("tool", "base", "cable"):
    before = on_disk[name]
    steps = [int(r["step"]) for r in csv.DictReader(open(f"{d}/{name}.csv"))]
    assert steps[:before] == list(range(before)), f"{name}.csv lost rows of the first ground station"
    assert all(a < b for a, b in zip(steps, steps[1:])), f"{name}.csv: steps not increasing"
    assert steps[-1] == 9999, f"{name}.csv ends at {steps[-1]}"
    gap = steps[before] - before
    assert steps[before:] == list(range(steps[before], 10000)), f"{name}.csv: gap after the rejoin"
    # Every step not on disk is accounted for: nothing of it arrived, or (just after the rejoin, before every
    # reader had matched) not this file's part.
    # The ground station continues after tool.csv's last row; the other files may stop a few rows earlier.
    lag = on_disk["tool"] - before
    assert gap == lag + s["steps_missing"] + s["row_gaps"][name], (name, gap, lag, s["steps_missing"], s["row_gaps"])
rows = sum(1 for _ in open(f"{d}/tool.csv")) - 1
m = s["controllers"]["ehgo"]
assert m["steps"] == rows, (m["steps"], rows)
gap = 10000 - rows
before = on_disk["tool"]
print(f"{before} rows from the first ground station, {gap} steps missed, rejoined at step {j['at_step']}; metrics over {rows} rows: max error {m['max_error_m']:.4f} m")
PY
pass "ground station killed and restarted at 1 kHz: the run went on, and the new one rejoined and logged to the end"
