#!/usr/bin/env bash
# Wall time of one calibration of the paper's targets (scenarios/calibration/paper.json): 100
# fitted evaluations of 9 configurations x 23 trials (207 trials each), plus the held-out terms
# at the start and at the best, on --jobs 2. Target: <= 60 min on a 2-core machine.
# Usage: benches/calibration_speed.sh [BUDGET] [OUT]  (OUT kept if given, else a scratch folder)
set -euo pipefail
cd "$(dirname "$0")/.."
budget=${1:-100}
cargo build --release --quiet
if [ -n "${2:-}" ]; then out=$2; else out=$(mktemp -d); trap 'rm -rf "$out"' EXIT; fi
start=$(date +%s.%N)
./target/release/aquamilr calibrate scenarios/calibration/paper.json --budget "$budget" --jobs 2 --out "$out"
end=$(date +%s.%N)
echo "calibration: $(echo "$end - $start" | bc) s of wall time for $budget evaluations"
grep '^\*\*Cost' "$out/report.md"
