#!/usr/bin/env bash
# The ground station refuses bad --live-* options with exit status 2 and a message naming the option, before it
# joins DDS: a bind address that is not loopback without a token (anyone reaching it could command the run), a
# token file that is missing or too short, a bad port, rate (below 1 Hz a command's answer waited for it), address
# or allowed origin.
source "$(dirname "$0")/../dds/lib.sh"
gs() { "$BIN/tandem-ground-station" --scenario "$PAPER" --domain "$DOMAIN" --no-stdin --out "$WORK/run" "$@" </dev/null; }
expect() {  # expect REGEX ARGS...: exit 2 and REGEX in the output
  local re=$1; shift
  out=$(gs "$@" 2>&1); st=$?
  [ $st -eq 2 ] || fail "'$*' exited $st (want 2): $out"
  grep -Eq -- "$re" <<<"$out" || fail "'$*': no /$re/ in: $out"
  echo "ok: $* -> $(grep -E -- "$re" <<<"$out" | head -1 | sed 's/.*\] //')"
}
expect "--live-bind 0\.0\.0\.0 is not loopback: .*--live-token-file" --live-port 8765 --live-bind 0.0.0.0
expect "--live-bind ::0? is not loopback" --live-port 8765 --live-bind ::
expect "--live-port = '70000': must be 0\.\.65535" --live-port 70000
expect "--live-rate-hz = '0': must be a number in \[1, 1000\]" --live-rate-hz 0
expect "--live-rate-hz = '0\.001': must be a number in \[1, 1000\]" --live-rate-hz 0.001
expect "--live-rate-hz = '0\.5': must be a number in \[1, 1000\]" --live-rate-hz 0.5
expect "--live-allow-origin = 'https://app\.foxglove\.dev/': an origin has no path" --live-port 8765 \
  --live-allow-origin https://app.foxglove.dev/
expect "--live-allow-origin = 'app\.foxglove\.dev': an origin is http://HOST\[:PORT\]" --live-port 8765 \
  --live-allow-origin app.foxglove.dev
expect "--live-bind = 'localhost': not an IP address" --live-port 8765 --live-bind localhost
expect "--live-token-file '$WORK/none': cannot read it" --live-port 8765 --live-token-file "$WORK/none"
printf 'short\n' >"$WORK/short"
expect "a token of at least 16 characters" --live-port 8765 --live-token-file "$WORK/short"
expect "--live-port needs a value" --live-port
[ ! -e "$WORK/run/tool.csv" ] || fail "a refused start wrote a run"
pass "bad live options refused with exit 2 before joining DDS"
