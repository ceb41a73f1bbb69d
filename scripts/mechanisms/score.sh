#!/usr/bin/env bash
# Scores mechanism overlays on the paper's ten claims with common random numbers.
#
# `score.sh base` first: the paper's experiments on this build's model into
# results/mechanisms/runs/base, compared trial by trial with results/paper (it prints
# "identical: N trials" or names what differs). Then for each NAME, `aquamilr reproduce` runs the
# five experiments with scenarios/mechanisms/NAME.json as the "calibrated" overlay into
# results/mechanisms/runs/NAME, reusing the default model's folders of runs/base (same model,
# same plans, same seeds: only the overlay's trials run), and writes the claim measures to
# results/mechanisms/variants/NAME.txt.
#
# usage: scripts/mechanisms/score.sh base | NAME...   (AQUAMILR=path/to/aquamilr picks a binary)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${AQUAMILR:-target/release/aquamilr}
[ -x "$bin" ] || { echo "no $bin: run cargo build --release first (or set AQUAMILR)" >&2; exit 2; }
mkdir -p results/mechanisms/runs results/mechanisms/variants
base=results/mechanisms/runs/base
if [ "${1:-}" = base ]; then
  rm -rf "$base"; mkdir -p "$base"; cp -r results/paper/. "$base/"
  nice -n 10 "$bin" reproduce --out "$base" > "$base.log" 2>&1 || { tail -5 "$base.log" >&2; exit 1; }
  grep -E "identical|differ" "$base.log" || true
  rm -rf "$base"/*/trajectories "$base"/calibrated/*/trajectories
  exit 0
fi
[ -f "$base/REPORT.md" ] || { echo "run scripts/mechanisms/score.sh base first" >&2; exit 2; }
for name in "$@"; do
  overlay=scenarios/mechanisms/$name.json
  [ -f "$overlay" ] || { echo "no overlay $overlay" >&2; exit 2; }
  dir=results/mechanisms/runs/$name
  rm -rf "$dir"; mkdir -p "$dir"
  for e in g_sweep xi_sweep amplitude_sweep omega_sweep controller; do cp -r "$base/$e" "$dir/"; done
  start=$(date +%s)
  if ! nice -n 10 "$bin" reproduce --reuse --out "$dir" --calibrated "$overlay" > "$dir.log" 2>&1; then
    echo "$name FAILED (see $dir.log)" >&2; tail -5 "$dir.log" >&2; continue
  fi
  end=$(date +%s)
  { echo "# $name: $(tr -d '\n ' < "$overlay")"; echo "(wall $((end - start)) s, $("$bin" --version))";
    python3 scripts/mechanisms/measures.py "$dir"; } > "results/mechanisms/variants/$name.txt"
  rm -rf "$dir"/*/trajectories "$dir"/calibrated/*/trajectories
  echo "done $name"
done
