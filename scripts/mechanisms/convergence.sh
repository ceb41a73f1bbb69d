#!/usr/bin/env bash
# Time-step convergence of a mechanism: benches/convergence.sh (the paper's cases on their sweeps'
# own seeds, 30 trials each, at dt and dt/4) with every key of an overlay set, written to
# results/mechanisms/convergence/NAME.md. NAME is scenarios/mechanisms/NAME.json, or a path to
# any overlay (scenarios/calibrated.json for the calibrated model), or `default` (no overlay).
#
# usage: scripts/mechanisms/convergence.sh NAME... [-- extra arguments for the bench]
#   SUFFIX=_fine scripts/mechanisms/convergence.sh slack5 -- --set sim.dt_s=0.00125
#   (the comparison from a finer step, written to NAME_fine.md)
set -euo pipefail
cd "$(dirname "$0")/../.."
names=(); extra=()
while [ $# -gt 0 ]; do
  if [ "$1" = -- ]; then shift; extra=("$@"); break; fi
  names+=("$1"); shift
done
mkdir -p results/mechanisms/convergence
for name in "${names[@]}"; do
  overlay=$name
  if [ "$name" = default ]; then overlay=$(mktemp --suffix=.json); echo '{}' > "$overlay"; fi
  [ -f "$overlay" ] || overlay=scenarios/mechanisms/$name.json
  [ -f "$overlay" ] || { echo "no overlay $name" >&2; exit 2; }
  mapfile -t sets < <(python3 scripts/mechanisms/overlay_keys.py "$overlay")
  label=$(basename "$overlay" .json)
  [ "$name" = default ] && label=default
  label=$label${SUFFIX:-}
  out=results/mechanisms/convergence/$label.md
  { echo "# Convergence, $label: $(tr -d '\n ' < "$overlay")"; echo;
    echo "\`${SUFFIX:+SUFFIX=$SUFFIX }scripts/mechanisms/convergence.sh $name${extra[*]:+ -- ${extra[*]}}\` ($(date -u +%Y-%m-%d), $(git rev-parse --short HEAD))"; echo;
    nice -n 10 benches/convergence.sh "${sets[@]}" "${extra[@]}"; } > "$out.partial"
  mv "$out.partial" "$out"
  tail -2 "$out"
done
