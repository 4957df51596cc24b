#!/usr/bin/env bash
# Layering check: no file under common/ includes a header of a process folder (base_uav/, tool_uav/,
# cable_sim/, ground_station/, sim/). Catches both forms: "tandem/<process>/..." (the folders' public
# headers) and a bare or relative name of a header that lives in a process folder ("commands.hpp",
# "../../ground_station/src/commands.hpp").
# usage: check_includes.sh SOURCE_DIR        exit 0 clean, 1 with every offending line listed
set -u
src=${1:?usage: check_includes.sh SOURCE_DIR}
cd "$src" || exit 2
process_dirs=(base_uav tool_uav cable_sim ground_station sim)
# Header names that exist in the process folders (their own headers, whatever their path).
declare -A own=() common_own=()
for d in "${process_dirs[@]}"; do
  [ -d "$d" ] || continue
  while IFS= read -r f; do own[$(basename "$f")]=1; done < <(find "$d" -name '*.h' -o -name '*.hpp')
done
# Header names common/ itself has: a bare include of one of those is common's own.
while IFS= read -r f; do common_own[$(basename "$f")]=1; done < <(find common -name '*.h' -o -name '*.hpp')
bad=0
while IFS= read -r line; do
  file=${line%%:*}
  rest=${line#*:}
  lineno=${rest%%:*}
  text=${rest#*:}
  [[ "$text" =~ include[[:space:]]*[\<\"]([^\>\"]+)[\>\"] ]] || continue
  inc=${BASH_REMATCH[1]}
  hit=""
  case "$inc" in
    tandem/base_uav/*|tandem/tool_uav/*|tandem/cable_sim/*|tandem/ground_station/*|tandem/sim/*) hit="a process folder's header" ;;
    *base_uav/*|*tool_uav/*|*cable_sim/*|*ground_station/*|sim/*|*/sim/*) hit="a path into a process folder" ;;
    *)
      name=${inc##*/}
      if [ -n "${own[$name]:-}" ] && [ -z "${common_own[$name]:-}" ]; then
        hit="a header of a process folder"
      fi ;;
  esac
  if [ -n "$hit" ]; then
    echo "layering: $file:$lineno: includes '$inc', $hit (common/ must not depend on base_uav/, tool_uav/, cable_sim/, ground_station/, sim/)"
    bad=1
  fi
done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' common --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.cc' --include='*.hh' --include='*.ipp' --include='*.inl')
[ "$bad" -eq 0 ] && echo "layering: common/ includes nothing from a process folder"
exit "$bad"
