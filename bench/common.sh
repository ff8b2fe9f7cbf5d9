# shellcheck shell=bash
# Shell functions and settings the bench scripts share. Source it after
# setting `root` (the repository) and `work` (a scratch folder); it copies
# the LAMMPS decks into $work, where every lmp command runs.

# The LAMMPS decks: granflow's own (bench/lammps), or a folder holding the
# same file names (in.state.lmp, in.shear.lmp, in.aqs.lmp, in.seed_3d.lmp,
# model.lmp, pair_dashpot.lmp, pair_harmonic.lmp, harmonic_table.py).
decks=${LAMMPS_DECKS:-$root/bench/lammps}
[ -f "$decks/in.state.lmp" ] || { echo "no LAMMPS decks in $decks (in.state.lmp missing)" >&2; exit 2; }
cp -r "$decks"/. "$work"/
mkdir -p "$work/states" "$work/bench" "$work/aqs"

# The median of numbers on standard input, separated by spaces.
median() { tr ' ' '\n' | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }

# Atom-steps/s of the timed run in a LAMMPS log: its "Performance" line's
# timesteps/s times N, after the atom count of LAMMPS's own loop line is
# checked against N.
lammps_atom_steps_per_second() {  # LOG N
  awk -v n="$2" '/^TIMED RUN BEGINS/{f=1} f && /^Loop time/{atoms=$(NF-1)}
    f && /^Performance/{if (atoms != n) {print "LAMMPS ran " atoms " atoms, not " n > "/dev/stderr"; exit 1}
      for(i=1;i<=NF;i++) if($(i+1) ~ /timesteps\/s/) {printf "%.4g", $i*n; exit}}' "$1"
}

# Makes OUT, a sheared state of N particles at PHI in DIM dimensions, with
# in.state.lmp, unless OUT exists: states are kept between runs. Extra
# arguments go to lmp (e.g. -var settle_steps 100 for a quick try).
lammps_state() {  # DIM N PHI OUT [LMP ARGS...]
  local dim=$1 n=$2 phi=$3 out=$4
  shift 4
  case $out in /*) ;; *) out=$PWD/$out ;; esac
  [ -f "$out" ] && return 0
  mkdir -p "$(dirname "$out")"
  (cd "$work" && lmp -in in.state.lmp -var dim "$dim" -var N "$n" -var phi "$phi" -var out "$out" \
     ${STATE_ARGS:-} "$@" -log none -screen none >/dev/null)
}
