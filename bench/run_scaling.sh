#!/usr/bin/env bash
# granflow's cost per atom-step against N (random relaxed starts, phi = 0.66,
# gammadot t0 = 2.5e-5, one thread). Writes a Markdown table.
# usage: bench/run_scaling.sh [GRANFLOW_BINARY] > table.md
# env:   SIZES (1024 ... 262144), ATOM_STEPS (1.31e8 at every N, so the run's
#        final frame, a cost per N and not per step, weighs the same at all N)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
sizes=${SIZES:-1024 4096 8192 16384 65536 131072 262144}
atom_steps=${ATOM_STEPS:-131072000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| N | steps | atom-steps/s | ns per atom-step | pair-list builds | peak RSS (bytes/particle) |"
echo "|---|---|---|---|---|---|"
for n in $sizes; do
  steps=$(( atom_steps / n ))
  /usr/bin/time -f "%M" -o "$work/rss" "$gf" md --quiet -o "$work/s$n.h5" --summary-json "$work/s$n.json" --threads 1 \
      --set system.particles=$n --set md.steps=$steps --set packing.relax_kinetic_energy=1e-5 \
      --set output.sample_every=1000 >/dev/null
  python3 - "$work/s$n.json" "$n" "$steps" "$(cat "$work/rss")" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); n = int(sys.argv[2]); rss = int(sys.argv[4]) * 1024
r = j["atom_steps_per_second"]
print(f"| {n} | {sys.argv[3]} | {r:.4g} | {1e9 / r:.1f} | {j['pair_list_builds']} | {rss / n:.0f} |")
PY
done
