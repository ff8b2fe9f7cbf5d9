#!/usr/bin/env bash
# The analysis targets (spectrum <= 0.2 s, C_pair to L/2 <= 2 s, vorticity
# <= 0.5 s, clusters <= 0.1 s per N = 65536 frame) on a fresh MD run file
# rather than bench_analysis's synthetic frame: md writes its first and last
# frames (output.snapshot_every = 0), analyze reads both. Prints the
# summary's totals and its per-snapshot times; the targets are per frame.
# env: THREADS (2), WORK (a temporary folder).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target granflow >/dev/null
work=${WORK:-$(mktemp -d)}
threads=${THREADS:-2}
build/granflow md --threads "$threads" -o "$work/big.h5" --overwrite --quiet --set system.particles=65536 \
  --set system.volume_fraction=0.66 --set shear.rate=1e-3 --set md.steps=200 --set output.snapshot_every=0
OMP_WAIT_POLICY=passive build/granflow analyze "$work/big.h5" --threads "$threads" --from-strain 0 --quiet \
  --overwrite -o "$work/big.analysis.h5" --summary-json "$work/big.json" >/dev/null
/usr/bin/python3 - "$work/big.json" <<'PYEOF'
import json, sys
j = json.load(open(sys.argv[1]))
per = j["seconds_per_snapshot"]
targets = {"spectrum": 0.2, "correlation": 2.0, "vorticity": 0.5, "clusters": 0.1}
print(f"| part | total over {j['snapshots']} snapshots (s) | per snapshot (s) | target per frame (s) |")
print("|---|---|---|---|")
for part, target in targets.items():
    print(f"| {part} | {j['seconds_' + part]:.3f} | {per[part]:.3f} | {target} |")
PYEOF
