#!/usr/bin/env bash
# deploy/launch.sh checks the scenario and its options once, with the programs' own parser, before it starts or
# makes anything (args: BIN SRC DOMAIN WORK; no DDS traffic: the participants are stand-ins, the check is the real
# tandem-ground-station --check-config):
# - a 3-D scenario, however its dimension is spelt (3, 3.0, "3", '3'), passes the check and gets the live server
#   on its default port as a planar one does (the ground station serves a 3-D run live); an explicit --live-port
#   is passed on;
# - a bad option value (--controller pid) or a bad scenario is printed once, on one line naming the option or key,
#   exit 2, no participant started, no run folder made (neither the default one nor --out);
# - the participants' --help lists --security-dir and --controller.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/bin" "$WORK/cwd"
# Stand-ins: each notes how it was started; the ground station's check is the real one.
for n in tandem-base-uav tandem-tool-uav tandem-cable-sim; do
  printf '#!/usr/bin/env bash\necho "%s $*" >>"%s/started.txt"\n' "$n" "$WORK" >"$WORK/bin/$n"
done
cat >"$WORK/bin/tandem-ground-station" <<GS
#!/usr/bin/env bash
for a in "\$@"; do [ "\$a" = --check-config ] && exec "$BIN/tandem-ground-station" "\$@"; done
echo "tandem-ground-station \$*" >>"$WORK/started.txt"
out=""; while [ \$# -gt 0 ]; do [ "\$1" = --out ] && out=\$2; shift; done
echo "step" >"\$out/tool.csv"
exit 0
GS
chmod +x "$WORK/bin/"*
launch() { (cd "$WORK/cwd" && TANDEM_BIN_DIR="$WORK/bin" timeout 60 "$SRC/deploy/launch.sh" "$@" --no-pin </dev/null); }

# --- 11: the dimension is the programs' reading of the scenario, not a pattern
n=0
for spelling in "3" "3.0" '"3"' "'3'"; do
  n=$((n + 1))
  sed "s/^dimension: 3\$/dimension: $spelling/" "$SRC/deploy/scenarios/paper3d.yaml" >"$WORK/space$n.yaml"
  grep -qxF "dimension: $spelling" "$WORK/space$n.yaml" || fail "paper3d.yaml: no 'dimension: 3' line to respell"
  : >"$WORK/started.txt"
  launch "$WORK/space$n.yaml" --domain "$DOMAIN" --out "$WORK/space$n" >"$WORK/space$n.out" 2>&1; s=$?
  [ $s -eq 0 ] || fail "dimension: $spelling: launch.sh exited $s: $(tail -3 "$WORK/space$n.out")"
  grep -q "^tandem-ground-station .*--live-port 8765" "$WORK/started.txt" ||
    fail "dimension: $spelling: the ground station is not given --live-port 8765: $(grep ground "$WORK/started.txt")"
done
: >"$WORK/started.txt"
launch "$PAPER" --domain "$DOMAIN" --out "$WORK/plane" >"$WORK/plane.out" 2>&1 || fail "planar launch: $(tail -3 "$WORK/plane.out")"
grep -q "^tandem-ground-station .*--live-port 8765" "$WORK/started.txt" || fail "planar: no --live-port 8765"
# An explicit port on a 3-D scenario: taken by the ground station's check and passed on.
: >"$WORK/started.txt"
launch "$WORK/space2.yaml" --domain "$DOMAIN" --out "$WORK/space_live" --live-port 9000 >"$WORK/space_live.out" 2>&1; s=$?
[ $s -eq 0 ] || fail "3-D with --live-port 9000: exit $s, want 0: $(cat "$WORK/space_live.out")"
grep -q "^tandem-ground-station .*--live-port 9000" "$WORK/started.txt" ||
  fail "3-D: --live-port 9000 not passed on: $(cat "$WORK/started.txt")"

# --- 14: a configuration error, once, before anything is started or made
refused() {  # refused NAME WANT_LINE ARGS...: exit 2, WANT_LINE the only line of output, nothing started or made
  local name=$1 want=$2; shift 2
  : >"$WORK/started.txt"
  rm -rf "$WORK/cwd/runs"
  launch "$@" --domain "$DOMAIN" >"$WORK/$name.out" 2>&1; local s=$?
  [ $s -eq 2 ] || fail "$name: launch.sh exited $s, want 2: $(cat "$WORK/$name.out")"
  [ "$(cat "$WORK/$name.out")" = "$want" ] || fail "$name: output is not the one line '$want': $(cat "$WORK/$name.out")"
  [ ! -s "$WORK/started.txt" ] || fail "$name: participants started: $(cat "$WORK/started.txt")"
  [ ! -e "$WORK/cwd/runs" ] || fail "$name: a run folder was made: $(find "$WORK/cwd/runs")"
}
refused controller "launch.sh: --controller = 'pid': must be sf or ehgo" "$PAPER" --controller pid
sed 's/^  length_m: 10.0$/  length_m: -1/' "$PAPER" >"$WORK/bad.yaml"
want=$("$BIN/tandem-sim" "$WORK/bad.yaml" 2>&1 | head -n 1 | sed 's/^tandem-sim: //')
[ -n "$want" ] || fail "tandem-sim accepted the bad scenario"
refused scenario "launch.sh: $want" "$WORK/bad.yaml"
refused lease "launch.sh: --lease-s = 'abc': must be a number of seconds in 0.1..3600" "$PAPER" --lease-s abc
refused mode "launch.sh: --mode must be lockstep or realtime" "$PAPER" --mode fast
refused out_dir "launch.sh: --controller = 'pid': must be sf or ehgo" "$PAPER" --controller pid --out "$WORK/cwd/runs/given"

# --- the participants' --help
for p in tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station; do
  "$BIN/$p" --help >"$WORK/$p.help" 2>&1 || fail "$p --help exited non-zero"
  for o in --security-dir --controller; do
    grep -q -- "^  $o " "$WORK/$p.help" || fail "$p --help does not list $o"
  done
done
pass "dimension read by the ground station (3, 3.0, \"3\", '3'); configuration errors printed once, nothing started or made; --help lists --security-dir"
