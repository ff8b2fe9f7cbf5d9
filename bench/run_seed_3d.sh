#!/usr/bin/env bash
# The seed's 3D production run: N = 65536, phi = 0.66, gammadot t0 = 2.5e-5
# to strain 5 on 2 threads, the energy series every 10 steps and a frame
# every 0.05 of strain; its wall time and peak RSS (/usr/bin/time), next to
# LAMMPS's rate for the same protocol on 2 MPI processes over LAMMPS_STEPS
# steps, scaled to the same number of steps.
#
# usage: bench/run_seed_3d.sh [GRANFLOW_BINARY] > table.md
# env:   STRAIN (default 5), LAMMPS_STEPS (default 20000), KEEP (a folder to
#        keep the run file in), STATES (default build/bench_states: LAMMPS makes
#        the N = 8192 state there with bench/lammps/in.state.lmp on first use;
#        the run's N = 65536 state is its 2x2x2 replica), STATE_ARGS (extra lmp
#        arguments for making it), LAMMPS_DECKS (default bench/lammps)
# Needs: lmp and mpirun (apt-get install lammps openmpi-bin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
strain=${STRAIN:-5}
lsteps=${LAMMPS_STEPS:-20000}
states=${STATES:-$root/build/bench_states}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
lammps_state 3 8192 0.66 "$states/state_d3_N8192_phi0.66.data"
python3 "$root/bench/replicate_data.py" "$states/state_d3_N8192_phi0.66.data" "$work/states/state_N65536_phi0.66.data" 2

out=${KEEP:-$work}/seed_3d
/usr/bin/time -f "%e %M" -o "$work/gf.time" "$gf" md --quiet --overwrite \
    -o "$out.h5" --summary-json "$out.json" --threads 2 \
    --set "system.initial=\"$work/states/state_N65536_phi0.66.data\"" --set md.skin=0.2 \
    --set shear.rate=2.5e-5 --set shear.strain="$strain" --set shear.scheme='"affine-remap"' \
    --set output.sample_every=10 --set output.snapshot_every=0.05 >/dev/null
read -r gf_wall gf_rss_kb < "$work/gf.time"
steps=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$out.json")

(cd "$work" && mpirun -np 2 --allow-run-as-root --oversubscribe lmp -in in.seed_3d.lmp \
    -var nsteps "$lsteps" -log lmp.log -screen none >/dev/null)
lmp_loop=$(awk '/TIMED RUN BEGINS/{f=1} f && /Loop time/{print $4; exit}' "$work/lmp.log")

awk -v s="$steps" -v w="$gf_wall" -v r="$gf_rss_kb" -v ls="$lsteps" -v ll="$lmp_loop" 'BEGIN{
  lw = ll / ls * s
  print "| code | steps | wall time (s) | atom-steps/s | peak RSS (MB) |"
  print "|---|---|---|---|---|"
  printf "| granflow, 2 threads | %d | %.0f | %.3g | %.0f |\n", s, w, s*65536/w, r/1024
  printf "| LAMMPS, 2 MPI (%d steps timed, scaled) | %d | %.0f | %.3g | |\n", ls, s, lw, s*65536/lw
  printf "\nratio of wall times (LAMMPS / granflow): %.2f\n", lw / w }'
