#!/bin/sh
# Remakes results/sensing/ (issue 21) from the checkout's root: four sweeps (330 trials), each
# sensed, and the random lattice's map scored at five radii r. About a minute on 2 cores; the
# numbers do not depend on the thread count. README.md in this folder reads them.
set -eu
cd "$(dirname "$0")/../.."
cargo build --release --quiet
A=target/release/aquamilr
for name in sensing sensing_dense_sparse sensing_thresholds sensing_thresholds_dense_sparse; do
  $A sweep "scenarios/sweeps/$name.json" --out "results/sensing/$name/sweep"
  $A sense "results/sensing/$name/sweep" --out "results/sensing/$name"
done
# AUC, precision and recall against r on the random lattice (the maps are the same at every r).
tmp=$(mktemp -d)
for r in 0.035 0.04 0.05 0.075 0.1; do
  $A sense results/sensing/sensing/sweep --radius-m "$r" --out "$tmp/r-$r" >/dev/null
  cp "$tmp/r-$r/scores.csv" "results/sensing/radius/scores-r$r.csv" 2>/dev/null ||
    { mkdir -p results/sensing/radius && cp "$tmp/r-$r/scores.csv" "results/sensing/radius/scores-r$r.csv"; }
done
rm -rf "$tmp"
