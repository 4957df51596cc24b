#!/usr/bin/env bash
# --lease-s (args: BIN SRC DOMAIN WORK): every participant refuses a lease outside 0.1..3600 s or not a number
# (exit 2, naming the option and the value) before it joins; a valid one is the lease of the built-in QoS it
# logs, and the last --lease-s given wins.
source "$(dirname "$0")/lib.sh"
for p in tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station; do
  extra=(); [ "$p" = tandem-ground-station ] && extra=(--no-stdin --out "$WORK/$p-run")
  for v in 0 0.05 5000 abc nan -1; do
    "$BIN/$p" --scenario "$PAPER" --domain "$DOMAIN" --lease-s "$v" "${extra[@]}" </dev/null >"$WORK/refuse.out" 2>&1
    s=$?
    [ $s -eq 2 ] || fail "$p --lease-s $v exited $s, want 2: $(tail -2 "$WORK/refuse.out")"
    grep -qF -- "--lease-s = '$v': must be a number of seconds in 0.1..3600" "$WORK/refuse.out" ||
      fail "$p --lease-s $v: no error naming it: $(tail -2 "$WORK/refuse.out")"
  done
  "$BIN/$p" --scenario "$PAPER" --domain "$DOMAIN" --log-dir "$WORK/logs" --lease-s 7 --lease-s 2.5 \
    --join-timeout-s 1 "${extra[@]}" </dev/null >"$WORK/$p.out" 2>&1
  grep -q "QoS: built-in: shared memory only, lease 2.500000 s" "$WORK/logs/$p.log" ||
    fail "$p --lease-s 2.5: not the lease of its QoS: $(grep -m1 QoS "$WORK/logs/$p.log")"
done
pass "the four participants refuse a bad --lease-s naming it and use a valid one (the last given)"
