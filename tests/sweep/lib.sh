# Shared by the tandem-sweep script tests. Usage: . lib.sh BIN_DIR SOURCE_DIR WORK_DIR
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
SWEEP="$BIN/tandem-sweep"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK"
# paper.yaml shortened to DURATION seconds, as WORK/paper_DURATION.yaml.
short_paper() {
  local d=$1 out="$WORK/paper_$1.yaml"
  sed "s/^duration_s: .*/duration_s: $d/" "$SRC/deploy/scenarios/paper.yaml" >"$out"
  grep -qx "duration_s: $d" "$out" || fail "paper.yaml has no top-level duration_s line"
  echo "$out"
}
# deploy/scenarios/NAME.yaml shortened to DURATION seconds, as WORK/NAME_DURATION.yaml.
short_scenario() {
  local name=$1 d=$2 out="$WORK/$1_$2.yaml"
  sed "s/^duration_s: .*/duration_s: $d/" "$SRC/deploy/scenarios/$name.yaml" >"$out"
  grep -qx "duration_s: $d" "$out" || fail "$name.yaml has no top-level duration_s line"
  echo "$out"
}
# A sweep of 18 runs of 2 s: three epsilons (the last one unstable at 1 kHz) x both controllers x 3 draws.
small_sweep() {
  short_paper 2 >/dev/null
  cat >"$WORK/small.yaml" <<'YAML'
scenario: paper_2.yaml
grid:
  tool.ehgo.epsilon_s: {values: [0.01, 0.003, 0.0012], scale: log}
controllers: [sf, ehgo]
monte_carlo:
  runs: 3
  seed: 11
  vary:
    tool.mass_kg: {uniform: [1.3, 1.7]}
    cable.lambda_kgpm: {normal: {mean: 0.5, std: 0.05, min: 0.4, max: 0.6}}
limits: {max_error_m: 0.5}   # SF peaks at 0.36 m on the paper run
YAML
  echo "$WORK/small.yaml"
}
