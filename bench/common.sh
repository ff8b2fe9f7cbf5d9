# Shell functions the bench scripts share; source it after setting `work`
# (a scratch folder holding the LAMMPS decks).

# The median of numbers on standard input, separated by spaces.
median() { tr ' ' '\n' | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }

# Atom-steps/s of the timed run in a LAMMPS log: its "Performance" line's
# timesteps/s times N, after the atom count of LAMMPS's own loop line is
# checked against N.
lammps_atom_steps_per_second() {  # LOG N
  awk -v n="$2" '/TIMED RUN BEGINS/{f=1} f && /^Loop time/{atoms=$(NF-1)}
    f && /^Performance/{if (atoms != n) {print "LAMMPS ran " atoms " atoms, not " n > "/dev/stderr"; exit 1}
      for(i=1;i<=NF;i++) if($(i+1) ~ /timesteps\/s/) {printf "%.4g", $i*n; exit}}' "$1"
}

# Makes OUT with LAMMPS deck MAKER (in.make_state.lmp or its 2D twin) at N
# and PHI, unless OUT exists: states are kept between runs.
lammps_state() {  # MAKER N PHI OUT
  [ -f "$4" ] || (cd "$work" && lmp -in "$1" -var N "$2" -var phi "$3" -var out "$4" -log none -screen none >/dev/null)
}
