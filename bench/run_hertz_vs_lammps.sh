#!/usr/bin/env bash
# The Hertzian law (contact.law = "hertz") against LAMMPS's
# pair_style gran/hertz/history without friction (bench/lammps_hertz): one
# steady sheared state of the same mixture from the same start, run by both
# engines at the same rate, time step and skin; the steady shear stress and
# pressure of each (means and block standard errors), their difference in
# combined standard errors, and the wall times (/usr/bin/time) and
# throughputs on the same number of cores. Writes Markdown.
#
# usage: bench/run_hertz_vs_lammps.sh [GRANFLOW_BINARY] > table.md
# env:   N (2048), PHI (0.66), RATE (gammadot t0, 1e-3), STRAIN (12),
#        STEADY (strain where the averages start, 1), BLOCKS (20),
#        EVERY (steps between samples, 20), KEEP (a folder to keep the outputs in),
#        LAW (hertz; linear runs the same protocol with the linear law and
#        gran/hooke, the control)
# Both run on one core (LAMMPS serial, granflow --threads 1), one after the other.
# Needs: lmp (apt-get install lammps), /usr/bin/python3 with numpy and h5py.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
n=${N:-2048}
phi=${PHI:-0.66}
rate=${RATE:-1e-3}
strain=${STRAIN:-12}
steady=${STEADY:-1}
blocks=${BLOCKS:-20}
every=${EVERY:-20}
law=${LAW:-hertz}
lmp_law=$([ "$law" = linear ] && echo hooke || echo hertz)
work=${KEEP:-$(mktemp -d)}
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"
cp "$root"/bench/lammps_hertz/*.lmp "$work"/
# The common start, made by LAMMPS (random placement relaxed at rest).
(cd "$work" && lmp -in in.make_state_hertz.lmp -var N "$n" -var phi "$phi" -var out state.data -log make.log \
    -screen none >/dev/null)
# Steps to the strain at granflow's default time step (linear t_c / 50) and
# rate gammadot = RATE / t0, t0 = eta / k_s, e = 0.7 (the deck's numbers).
steps=$(/usr/bin/python3 -c "
import math, sys
eta = math.sqrt(2.0 / ((math.pi / math.log(1 / 0.7)) ** 2 + 1.0))
dt = math.pi / math.sqrt(2.0 - eta * eta) / 50.0
print(math.ceil(float(sys.argv[2]) / (float(sys.argv[1]) / eta * dt)))" "$rate" "$strain")
/usr/bin/time -f "%e %M" -o "$work/lmp.time" lmp -in "$work/in.shear_hertz.lmp" -var data "$work/state.data" \
    -var nsteps "$steps" -var rate "$rate" -var every "$every" -var series "$work/lammps_series.txt" -var law "$lmp_law" \
    -log "$work/lmp.log" -screen none >/dev/null
/usr/bin/time -f "%e %M" -o "$work/gf.time" "$gf" md --quiet --overwrite -o "$work/gf.h5" \
    --summary-json "$work/gf.json" --threads 1 --set "contact.law=\"$law\"" \
    --set "system.initial=\"$work/state.data\"" --set md.steps="$steps" --set shear.rate="$rate" \
    --set md.skin=0.2 --set output.sample_every="$every" --set output.steady_strain="$steady" >/dev/null
echo "contact.law = \"$law\" (LAMMPS: $([ "$law" = linear ] && echo gran/hooke || echo gran/hertz/history)), N = $n, phi = $phi, gammadot t0 = $rate, $steps steps (strain $strain), averages over strain > $steady in $blocks blocks"
echo
/usr/bin/python3 "$root/bench/hertz_compare.py" "$work/gf.h5" "$work/lammps_series.txt" "$steady" "$blocks" "$law"
read -r lw lrss < "$work/lmp.time"
read -r gw grss < "$work/gf.time"
lrate=$(awk -v n="$n" '/TIMED RUN BEGINS/{f=1} f && /^Performance/{for(i=1;i<=NF;i++) if($(i+1) ~ /timesteps\/s/) {printf "%.4g", $i*n; exit}}' "$work/lmp.log")
grate=$(/usr/bin/python3 -c "import json,sys; print('%.4g' % json.load(open(sys.argv[1]))['atom_steps_per_second'])" "$work/gf.json")
echo
echo "| engine (1 core) | wall time (s) | atom-steps/s of the shear run | peak RSS (MB) |"
echo "|---|---|---|---|"
echo "| LAMMPS $([ "$law" = linear ] && echo gran/hooke || echo gran/hertz/history) | $lw | $lrate | $(awk -v k="$lrss" 'BEGIN{printf "%.0f", k/1024}') |"
echo "| granflow contact.law = \"$law\" | $gw | $grate | $(awk -v k="$grss" 'BEGIN{printf "%.0f", k/1024}') |"
echo
awk -v lw="$lw" -v gw="$gw" -v lr="$lrate" -v gr="$grate" 'BEGIN{
  printf "speed ratio granflow / LAMMPS: %.2f (wall times, set-up included), %.2f (atom-steps/s of the shear runs)\n", lw / gw, gr / lr }'
