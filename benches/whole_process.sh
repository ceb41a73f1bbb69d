#!/usr/bin/env bash
# Whole-process speed of `aquamilr run` (start, simulate, write every output, exit), this
# checkout against the previous release built in the same run, and MuJoCo at 1 ms on the same
# scene when its Python package is there.
#
#   benches/whole_process.sh [BASE]     BASE: the commit to compare with (default 13efc4c, the
#                                       last commit of physics v2, before issue 20)
#   RUNS=5 MUJOCO_PYTHON=python3 benches/whole_process.sh
#
# Each case runs RUNS times, interleaved (this checkout, the base, this checkout, ...), and the
# median wall time is kept; seconds per simulated minute = median x 60 / simulated seconds (the
# trial ends when it leaves the lattice, so a run of max_time 60 s simulates less). The base is
# built once into target/whole_process/<commit> (a git worktree and its own target dir) and kept.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
base=${1:-13efc4c}
runs=${RUNS:-5}
mujoco_python=${MUJOCO_PYTHON:-python3}

cargo build --release --quiet -p aquamilr-cli
current="$root/target/release/aquamilr"
base_commit=$(git rev-parse --short "$base")
base_dir="$root/target/whole_process/$base_commit"
if [ ! -x "$base_dir/target/release/aquamilr" ]; then
  rm -rf "$base_dir/src"
  git worktree prune
  git worktree add --detach --force "$base_dir/src" "$base_commit" > /dev/null
  echo "building $base_commit (once) ..." >&2
  (cd "$base_dir/src" && CARGO_TARGET_DIR="$base_dir/target" cargo build --release --quiet -p aquamilr-cli)
  git worktree remove --force "$base_dir/src"
fi
previous="$base_dir/target/release/aquamilr"

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# run BINARY ARGS... -> "wall_s simulated_s" (wall from the shell, simulated from run's summary line)
one_run() {
  local binary=$1
  shift
  local start end line
  start=$(date +%s.%N)
  line=$("$binary" run "$@" --out "$scratch/run" 2> /dev/null | tail -n 1)
  end=$(date +%s.%N)
  rm -rf "$scratch/run"
  local simulated
  simulated=$(sed -E 's/.* in ([0-9.]+) s .*/\1/' <<< "$line")
  echo "$(echo "$end - $start" | bc -l) $simulated"
}

median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

declare -A per_minute
measure() {
  local name=$1
  shift
  : > "$scratch/current" && : > "$scratch/previous"
  local simulated_now simulated_before
  for _ in $(seq "$runs"); do
    read -r wall simulated_now < <(one_run "$current" "$@")
    echo "$wall" >> "$scratch/current"
    read -r wall simulated_before < <(one_run "$previous" "$@")
    echo "$wall" >> "$scratch/previous"
  done
  local now before
  now=$(median < "$scratch/current")
  before=$(median < "$scratch/previous")
  per_minute[$name]=$(echo "$now * 60 / $simulated_now" | bc -l)
  printf '%-40s %8.3f s for %5.1f s simulated = %6.3f s/min   (%s: %8.3f s = %6.3f s/min, %s x)\n' \
    "$name" "$now" "$simulated_now" "${per_minute[$name]}" "$base_commit" "$before" \
    "$(echo "$before * 60 / $simulated_before" | bc -l)" \
    "$(printf '%.2f' "$(echo "($before / $simulated_before) / ($now / $simulated_now)" | bc -l)")"
}

echo "median of $runs, $(nproc) cores, $(uname -m); this checkout $(git rev-parse --short HEAD) against $base_commit"
measure "regular lattice, seed 2, max 60 s" scenarios/regular_lattice.json --seed 2 --set trial.max_time_s=60
measure "open water, 20 s" scenarios/regular_lattice.json --seed 2 --set lattice.layout=none --set trial.max_time_s=20
measure "open water, 80 s" scenarios/regular_lattice.json --seed 2 --set lattice.layout=none --set trial.max_time_s=80

if "$mujoco_python" -c 'import mujoco' 2> /dev/null; then
  for _ in $(seq "$runs"); do "$mujoco_python" benches/mujoco_scene.py 60; done > "$scratch/mujoco"
  mujoco_s=$(median < "$scratch/mujoco")
  version=$("$mujoco_python" -c 'import mujoco; print(mujoco.__version__)')
  printf 'MuJoCo %s, same lattice, 1 ms, 60 s: %.3f s; aquamilr (regular lattice) is %.1f x faster\n' \
    "$version" "$mujoco_s" "$(echo "$mujoco_s / ${per_minute["regular lattice, seed 2, max 60 s"]}" | bc -l)"
else
  echo "MuJoCo: not installed for $mujoco_python (pip install mujoco, or MUJOCO_PYTHON=...)"
fi
