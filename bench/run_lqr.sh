#!/usr/bin/env bash
# LQR peers (python-control/slycot, scipy) and the criterion bench benches/control.rs, in one run.
#   bench/run_lqr.sh            (needs bench/.venv with numpy, scipy, control, slycot)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
py="${PYTHON:-$here/.venv/bin/python}"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
"$py" "$here/lqr_peers.py" | tee "$here/lqr_peer_results.md"
cd "$(dirname "$here")"
cargo bench --bench control
