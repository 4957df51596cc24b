#!/usr/bin/env bash
# An unwritable log folder (args: BIN SRC DOMAIN WORK): every participant given --log-dir on a read-only folder
# must stop with exit 2 and a message naming the folder and the OS error (not abort on an uncaught exception),
# and deploy/launch.sh with its run folder there must stop at its own mkdir with a message, exit 2, starting
# nothing. Tests run as root, and root ignores permission bits: the folder is a read-only bind mount inside a
# private mount namespace (unshare -m), invisible to everything else on the machine.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/ro"
if ! unshare -m sh -c "mount --bind '$WORK/ro' '$WORK/ro' && mount -o remount,bind,ro '$WORK/ro' && ! touch '$WORK/ro/x' 2>/dev/null"; then
  echo "SKIP: cannot make a read-only bind mount in a private mount namespace here"
  exit 77
fi
cat >"$WORK/inner.sh" <<INNER
set -u
mount --bind '$WORK/ro' '$WORK/ro' && mount -o remount,bind,ro '$WORK/ro' || exit 99
for n in tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station; do
  timeout 20 "$BIN/\$n" --scenario "$PAPER" --domain "$DOMAIN" --log-dir "$WORK/ro/logs" >"$WORK/\$n.out" 2>&1
  echo "\$n \$?" >>"$WORK/status"
  # An existing folder that takes no file.
  timeout 20 "$BIN/\$n" --scenario "$PAPER" --domain "$DOMAIN" --log-dir "$WORK/ro" >"$WORK/\$n.existing.out" 2>&1
  echo "\$n.existing \$?" >>"$WORK/status"
done
TANDEM_BIN_DIR="$BIN" timeout 30 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" ${TOLERANT[*]} --out "$WORK/ro/run" </dev/null >"$WORK/launch.out" 2>&1
echo "launch \$?" >>"$WORK/status"
INNER
unshare -m bash "$WORK/inner.sh" || fail "the read-only mount failed inside the namespace"
for n in tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station; do
  for v in "$n" "$n.existing"; do
    s=$(awk -v n="$v" '$1 == n {print $2}' "$WORK/status")
    folder="$WORK/ro/logs"; [ "$v" = "$n" ] || folder="$WORK/ro"
    [ "$s" = 2 ] || fail "$v with --log-dir $folder (read-only) exited ${s:-?} (want 2): $(tail -3 "$WORK/$v.out")"
    grep -q -- "'$folder'" "$WORK/$v.out" || fail "$v: the message does not name $folder: $(tail -3 "$WORK/$v.out")"
    grep -q "Read-only file system" "$WORK/$v.out" || fail "$v: the message does not give the OS error: $(tail -3 "$WORK/$v.out")"
  done
done
s=$(awk '$1 == "launch" {print $2}' "$WORK/status")
[ "$s" = 2 ] || fail "launch.sh with --out on a read-only folder exited ${s:-?} (want 2): $(tail -5 "$WORK/launch.out")"
grep -q "cannot create run folder '$WORK/ro/run'" "$WORK/launch.out" || fail "launch.sh did not name the folder: $(tail -5 "$WORK/launch.out")"
! grep -q "ground station exited" "$WORK/launch.out" || fail "launch.sh started the participants anyway: $(tail -5 "$WORK/launch.out")"
pass "every participant and launch.sh stop with exit 2 naming the read-only folder and the OS error"
