#!/usr/bin/env bash
# Time-step convergence of the paper's experiments: 30 trials per case on the sweeps' own seeds
# at the default step and at a quarter of it; prints a Markdown table (docs/model.md's, "Time step and convergence") and whether
# every case agrees. Arguments go to the bench: --trials N, --factor F, --jobs N, --only TEXT.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench -q -p aquamilr-cli --bench convergence -- "$@"
