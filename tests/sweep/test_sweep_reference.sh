#!/usr/bin/env bash
# A sweep's run is tandem-sim's run: with --keep-runs its tool.csv, base.csv and cable.csv are byte-identical to
# tandem-sim's for the same scenario and controller, and its results.csv metrics equal tandem-sim's summary.json.
# Usage: test_sweep_reference.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
paper=$(short_paper 3)
cat >"$WORK/both.yaml" <<'YAML'
scenario: paper_3.yaml
controllers: [sf, ehgo]
YAML
"$SWEEP" "$WORK/both.yaml" --out "$WORK/sweep" --keep-runs >"$WORK/sweep.out" 2>&1 || fail "sweep: $(cat "$WORK/sweep.out")"
"$BIN/tandem-sim" "$paper" --controller both --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim: $(cat "$WORK/sim.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sweep/runs/0/$f" "$WORK/sim/sf/$f" || fail "sf $f differs from tandem-sim's"
  cmp "$WORK/sweep/runs/1/$f" "$WORK/sim/ehgo/$f" || fail "ehgo $f differs from tandem-sim's"
done
python3 - "$WORK/sweep/results.csv" "$WORK/sim/summary.json" <<'PY' || fail "results.csv metrics differ from summary.json"
import csv, json, sys
rows = {r["tool.controller"]: r for r in csv.DictReader(open(sys.argv[1]))}
summary = json.load(open(sys.argv[2]))["controllers"]
for ctl in ("sf", "ehgo"):
    for key in ("rms_error_m", "max_error_m", "rms_error_5_10_m", "final_error_m"):
        # A value that means nothing (no step in the metrics window) is empty in results.csv, null in summary.json.
        a, b = (float(rows[ctl][key]) if rows[ctl][key] != "" else None), summary[ctl][key]
        assert a == b, (ctl, key, a, b)
    assert rows[ctl]["status"] == "ok", rows[ctl]
PY
# Without --keep-runs nothing but the sweep's own files.
"$SWEEP" "$WORK/both.yaml" --out "$WORK/lean" >/dev/null 2>&1 || fail "lean sweep"
[ -e "$WORK/lean/runs" ] && fail "runs/ written without --keep-runs"
echo "PASS: the sweep's runs are tandem-sim's, byte for byte; metrics equal summary.json"
