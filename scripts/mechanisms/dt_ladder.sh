#!/usr/bin/env bash
# Convergence with power: every configuration of the paper's five sweeps, TRIALS trials each (120
# by default; trials 0-29 are the sweep's own), at each time step of DTS, with an overlay's keys
# set. The outcome counts go to results/mechanisms/convergence/ladder/LABEL/dt_<dt>.csv (those of
# trials 0-29 to dt_<dt>_first30.csv, each trial's outcome to dt_<dt>_trials.csv), and
# scripts/mechanisms/ladder_table.py prints them side by side with the project's agreement rule.
#
# 30 trials a case tell 30/30 from 27/30 by the rule, but not a true 0.95 from a true 0.9: two
# runs of the same model on other seeds differ that much. The ladder asks whether a difference
# between steps grows or shrinks with the step, on four times the trials.
#
# usage: scripts/mechanisms/dt_ladder.sh LABEL [OVERLAY.json]
#   TRIALS=120 DTS="0.005 0.0025 0.00125" scripts/mechanisms/dt_ladder.sh default
#   scripts/mechanisms/dt_ladder.sh calibrated scenarios/calibrated.json
set -euo pipefail
cd "$(dirname "$0")/../.."
label=$1; overlay=${2:-}
trials=${TRIALS:-120}; dts=${DTS:-0.005 0.0025 0.00125}
bin=target/release/aquamilr
[ -x "$bin" ] || cargo build --release -q
out=results/mechanisms/convergence/ladder/$label
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
for dt in $dts; do
  csv=$out/dt_$dt.csv
  if [ -f "$csv" ]; then echo "$csv exists: kept" >&2; continue; fi
  for sweep in g_sweep xi_sweep amplitude_sweep omega_sweep controller; do
    python3 - "scenarios/sweeps/$sweep.json" "$overlay" "$dt" "$work/$sweep.json" <<'PY'
import json, os, sys
sweep_path, overlay_path, dt, out = sys.argv[1:]
sweep = json.load(open(sweep_path))
sweep['base'] = os.path.abspath(os.path.join(os.path.dirname(sweep_path), sweep['base']))
fixed = dict(sweep.get('set', {}))
sys.path.insert(0, 'scripts/mechanisms')
from overlay_keys import leaves
if overlay_path:
    fixed.update(dict(leaves(json.load(open(overlay_path)))))
fixed['sim.dt_s'] = float(dt)
sweep['set'] = fixed
json.dump(sweep, open(out, 'w'))
PY
    nice -n 10 "$bin" sweep "$work/$sweep.json" --trials "$trials" --out "$work/$sweep-$dt" >&2
  done
  python3 - "$work" "$dt" > "$csv.partial" <<'PY'
import csv, sys
work, dt = sys.argv[1:]
print('experiment,configuration,trials,traversed,jammed,motor_failure,timeout,mean_speed_m_s')
for sweep in ['g_sweep', 'xi_sweep', 'amplitude_sweep', 'omega_sweep', 'controller']:
    for row in csv.DictReader(open(f'{work}/{sweep}-{dt}/summary.csv')):
        name = ' '.join(f'{k}={row[k]}' for k in row if k not in ('n', 'traversed', 'jammed', 'motor_failure', 'timeout') and '.' in k)
        print(f"{sweep},{name},{row['n']},{row['traversed']},{row['jammed']},"
              f"{row['motor_failure']},{row['timeout']},{row['mean_speed_m_s']}")
PY
  python3 - "$work" "$dt" > "$out/dt_${dt}_trials.csv" <<'PY'
import csv, sys
work, dt = sys.argv[1:]
print('experiment,configuration,trial,outcome')
for sweep in ['g_sweep', 'xi_sweep', 'amplitude_sweep', 'omega_sweep', 'controller']:
    for row in csv.DictReader(open(f'{work}/{sweep}-{dt}/trials.csv')):
        name = ' '.join(f'{k}={row[k]}' for k in row if '.' in k)
        print(f"{sweep},{name},{row['trial']},{row['outcome']}")
PY
  python3 - "$work" "$dt" > "$out/dt_${dt}_first30.csv" <<'PY'
import csv, sys
from collections import OrderedDict
work, dt = sys.argv[1:]
print('experiment,configuration,trials,traversed,jammed,motor_failure,timeout,mean_speed_m_s')
for sweep in ['g_sweep', 'xi_sweep', 'amplitude_sweep', 'omega_sweep', 'controller']:
    groups = OrderedDict()
    for row in csv.DictReader(open(f'{work}/{sweep}-{dt}/trials.csv')):
        if int(row['trial']) >= 30:
            continue
        name = ' '.join(f'{k}={row[k]}' for k in row if '.' in k)
        groups.setdefault(name, []).append(row)
    for name, rows in groups.items():
        count = lambda kind: sum(r['outcome'] == kind for r in rows)
        speed = sum(float(r['mean_speed_m_s']) for r in rows) / len(rows)
        print(f"{sweep},{name},{len(rows)},{count('traversed')},{count('jammed')},"
              f"{count('motor_failure')},{count('timeout')},{speed}")
PY
  mv "$csv.partial" "$csv"
  echo "$csv" >&2
done
