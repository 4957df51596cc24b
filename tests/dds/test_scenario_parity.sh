#!/usr/bin/env bash
# The in-process and the distributed runners accept and refuse the same scenarios: each bad scenario below is
# given to tandem-sim and to the four participants (which load it at start-up); every one must refuse it before
# joining DDS, exit 2 (configuration error), and name the same key. A participant that accepted one would
# join the domain and time out (--join-timeout-s 2): that fails the test too.
source "$(dirname "$0")/lib.sh"
S="$WORK/scenarios"; mkdir -p "$S"

# bad NAME SED-EXPRESSION: $PAPER edited by the expression (which must change it).
bad() {
  sed -e "$2" "$PAPER" >"$S/$1.yaml" || fail "cannot write $S/$1.yaml"
  cmp -s "$PAPER" "$S/$1.yaml" && fail "$1: the edit '$2' changed nothing"
  return 0
}
bad segments_257 's/^  segments: 10$/  segments: 257/'
bad segments_1000 's/^  segments: 10$/  segments: 1000/'
bad stiffness_1e20 's/^  axial_stiffness_n: 1.0e5 /  axial_stiffness_n: 1e20 /'
bad damping_1e300 's/^  damping_ratio: 0.5 /  damping_ratio: 1e300 /'
bad duration_0_steps 's/^duration_s: 10.0$/duration_s: 0.0004/'
bad duplicate_key 's/^  length_m: 10.0$/  length_m: 10.0\n  length_m: 12.0/'
bad second_document '$ a ---\nname: other'
bad gain_negative 's/k1_per_s2: 4.0/k1_per_s2: -4/'
bad waypoint_beyond_guard 's/position_m: \[7.0, 2.0\]/position_m: [9.5, 1.0]/'
bad waypoint_duration_1e300 's/duration_s: 5.0}/duration_s: 1e300}/'
bad waypoint_tilt 's/duration_s: 5.0}/duration_s: 0.05}/'
bad waypoint_far 's/position_m: \[7.0, 2.0\]/position_m: [1e300, 2.0]/'
bad step_50m_on_10m_cable 's/x: {kind: sinusoid, amplitude_m: 0.1, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}/x: {kind: step, amplitude_m: 50, start_s: 1.0}/'
bad amplitude_1e300 's/amplitude_m: 0.1/amplitude_m: 1e300/'
bad frequency_1e12 's/angular_frequency_radps: 1.0/angular_frequency_radps: 1e12/'
bad model_mass_negative 's/^  inertia_kgm2: 0.03$/  inertia_kgm2: 0.03\n  controller_model: {mass_kg: -1}/'
bad model_unknown_key 's/^  inertia_kgm2: 0.03$/  inertia_kgm2: 0.03\n  controller_model: {lambda_kgpm: 0.4}/'
bad unknown_key 's/^name: paper$/name: paper\nspeed_mps: 3/'
# 50 MB under an unknown key (sparse: no disk, and it must be refused from its size alone).
cp "$PAPER" "$S/oversized.yaml" && truncate -s 50M "$S/oversized.yaml"

# key OUTPUT FILE: the first key path named in a refusal ("scenario:" for errors of the whole file), or for
# errors about the file itself (its size) the message that follows its name.
key() {
  local k
  k=$(grep -oE "scenario(\.[A-Za-z0-9_]+(\[[0-9]+\])*)*(:| =)" "$1" | head -1)
  [ -n "$k" ] && { echo "$k"; return; }
  grep -oF -- "$2: " "$1" >/dev/null && grep -o -- "$2: .*" "$1" | head -1 | cut -c1-300 | sed "s|^$2: ||"
}

n=0
for f in "$S"/*.yaml; do
  name=$(basename "$f" .yaml)
  timeout 60 "$BIN/tandem-sim" "$f" --out "$WORK/sim-$name" >"$WORK/$name.sim.out" 2>&1
  rc=$?
  [ $rc -eq 2 ] || fail "$name: tandem-sim exited $rc, expected 2: $(tail -3 "$WORK/$name.sim.out")"
  want=$(key "$WORK/$name.sim.out" "$f")
  [ -n "$want" ] || fail "$name: tandem-sim names no key: $(tail -3 "$WORK/$name.sim.out")"
  for p in tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station; do
    extra=(); [ $p = tandem-ground-station ] && extra=(--no-stdin --out "$WORK/gs-$name")
    timeout 60 "$BIN/$p" --scenario "$f" --domain "$DOMAIN" --join-timeout-s 2 --log-dir "$WORK/logs-$name" "${extra[@]}" \
      </dev/null >"$WORK/$name.$p.out" 2>&1
    rc=$?
    [ $rc -eq 2 ] || fail "$name: $p exited $rc, expected 2 (tandem-sim refused it: $want): $(tail -3 "$WORK/$name.$p.out")"
    got=$(key "$WORK/$name.$p.out" "$f")
    [ "$got" = "$want" ] || fail "$name: $p names '$got', tandem-sim '$want': $(tail -2 "$WORK/$name.$p.out")"
  done
  echo "$name: all five refuse it, exit 2, naming '$want'"
  n=$((n + 1))
done
[ $n -ge 17 ] || fail "only $n scenarios tried"
pass "$n bad scenarios refused alike by tandem-sim and the four participants"
