#!/usr/bin/env bash
# Bad input. Every case must exit with a code in 1..127 (no crash, no
# signal), print nothing on stdout and exactly one line on stderr naming the
# key, value or file, and create or change no file (the whole work
# directory is compared before and after: list, sizes, modes, checksums).
. "$(dirname "$0")/lib.sh" "$@"

# Inputs: a small finished run (run file, checkpoint, summary) and an
# exported 3D and 2D state, all made before any bad case.
mkdir inputs
BASE=(--set system.particles=256 --set packing.relax_kinetic_energy=1e-3 --set shear.rate=0.01
  --set md.steps=20 --set output.sample_every=5 --threads 2 --quiet)
expect_ok prep md "${BASE[@]}" -o inputs/existing.h5 --summary-json inputs/existing.json ||
  { echo "cannot prepare the inputs"; finish; }
expect_ok prep2d md "${BASE[@]}" --set system.dimension=2 --set system.volume_fraction=0.8 -o inputs/run2d.h5
expect_ok export3d export inputs/existing.h5 -o inputs/good.xyz
expect_ok export2d export inputs/run2d.h5 -o inputs/good2d.xyz
check "a good xyz can be read (sanity)" "$GRANFLOW" md "${BASE[@]}" --set 'system.initial="inputs/good.xyz"' \
  --print-config >/dev/null
cd inputs || exit 1
printf 'hello world\nthis is not a state file\n' >garbage.txt
: >empty.xyz
head -n 200 good.xyz >truncated.xyz                       # declares 256 particles
awk 'NR == 10 { $3 = "abc" } { print }' good.xyz >badnum.xyz
awk 'NR == 12 { $1 = "X" } { print }' good.xyz >badspecies.xyz
sed '2s/Lattice="[^"]*"/Lattice="1 2 3"/' good.xyz >badlattice.xyz
awk 'NR == 1 { print; next } NR == 2 { sub(/Properties=[^ ]*/, "Properties=species:S:1:velo:R:3:radius:R:1") } { print }' \
  good.xyz >nopos.xyz
awk 'NR == 3 { $8 = "-0.5" } { print }' good.xyz >negradius.xyz
$CHECK make-foreign foreign.h5
head -c 4000 existing.h5 >truncated.h5
head -n 25 "$DATA/tiny_sphere.data" >truncated.data      # Atoms section cut short
cp existing.checkpoint.h5 orphan.checkpoint.h5             # a checkpoint without its run file
mkdir adir
printf '[system]\npartcles = 512\n' >bad_key.toml
printf '[sytem]\nparticles = 512\n' >bad_section.toml
printf '[system]\nparticles = "many"\n' >bad_type.toml
printf '[shear]\nrate = nan\n' >bad_nan.toml
printf '[shear]\nrate = -inf\n' >bad_inf.toml
printf '[system\nparticles = 512\n' >bad_toml.toml
printf 'particles = 512\n' >no_section.toml
cd "$WORK" || exit 1

O=(-o out.h5 --threads 2)
bad() { expect_clean_error "$@"; }

# ---- config keys and values --------------------------------------------------------
bad unknown-key 'system\.partcles' md "${O[@]}" --set system.partcles=512
bad unknown-key-file 'partcles' md "${O[@]}" -c inputs/bad_key.toml
bad unknown-section 'sytem' md "${O[@]}" -c inputs/bad_section.toml
bad key-without-section 'particles' md "${O[@]}" -c inputs/no_section.toml
bad wrong-type-string 'system\.particles' md "${O[@]}" --set 'system.particles="many"'
bad wrong-type-float 'system\.particles' md "${O[@]}" --set system.particles=512.5
bad wrong-type-file 'system\.particles' md "${O[@]}" -c inputs/bad_type.toml
bad wrong-type-bool 'shear\.rate' md "${O[@]}" --set shear.rate=true
bad unquoted-string 'system\.initial' md "${O[@]}" --set system.initial=state.xyz
bad set-without-value 'system\.particles' md "${O[@]}" --set system.particles
bad particles-odd 'system\.particles' md "${O[@]}" --set system.particles=513
bad particles-two 'system\.particles' md "${O[@]}" --set system.particles=2
bad particles-negative 'system\.particles' md "${O[@]}" --set system.particles=-512
bad dimension-4 'system\.dimension' md "${O[@]}" --set system.dimension=4
bad phi-zero 'system\.volume_fraction' md "${O[@]}" --set system.volume_fraction=0
bad phi-negative 'system\.volume_fraction' md "${O[@]}" --set system.volume_fraction=-0.1
bad phi-one 'system\.volume_fraction' md "${O[@]}" --set system.volume_fraction=1
bad phi-dense-3d 'system\.volume_fraction' md "${O[@]}" --set system.volume_fraction=0.8
bad phi-dense-2d 'system\.volume_fraction' md "${O[@]}" --set system.dimension=2 --set system.volume_fraction=0.95
bad size-ratio 'system\.size_ratio' md "${O[@]}" --set system.size_ratio=0.5
bad seed-negative 'system\.seed' md "${O[@]}" --set system.seed=-1
bad restitution-0 'contact\.restitution' md "${O[@]}" --set contact.restitution=0
bad restitution-1.5 'contact\.restitution' md "${O[@]}" --set contact.restitution=1.5
bad stiffness-0 'contact\.stiffness' md "${O[@]}" --set contact.stiffness=0
bad rate-negative 'shear\.rate' md "${O[@]}" --set shear.rate=-1e-3
bad rate-nan 'shear\.rate' md "${O[@]}" --set shear.rate=nan
bad rate-inf 'shear\.rate' md "${O[@]}" --set shear.rate=inf
bad rate-nan-file 'shear\.rate' md "${O[@]}" -c inputs/bad_nan.toml
bad rate-inf-file 'shear\.rate' md "${O[@]}" -c inputs/bad_inf.toml
bad strain-negative 'shear\.strain' md "${O[@]}" --set shear.strain=-1
bad strain-zero 'shear\.strain' md "${O[@]}" --set shear.strain=0
bad scheme 'shear\.scheme' md "${O[@]}" --set 'shear.scheme="leapfrog"'
bad dt-negative 'md\.dt' md "${O[@]}" --set md.dt=-0.01
bad dt-too-big 'md\.dt' md "${O[@]}" --set md.dt=0.5
bad dt-nan 'md\.dt' md "${O[@]}" --set md.dt=nan
bad steps-negative 'md\.steps' md "${O[@]}" --set md.steps=-5
bad unsheared-no-steps 'md\.steps' md "${O[@]}" --set shear.rate=0
bad skin-zero 'md\.skin' md "${O[@]}" --set md.skin=0
bad box-too-small 'box|system\.particles' md "${O[@]}" --set system.particles=8
bad sample-every-0 'output\.sample_every' md "${O[@]}" --set output.sample_every=0
bad checkpoint-every-negative 'output\.checkpoint_every' md "${O[@]}" --set output.checkpoint_every=-1
bad relax-steps-0 'packing\.relax_max_steps' md "${O[@]}" --set packing.relax_max_steps=0
bad config-missing 'nope\.toml' md "${O[@]}" -c inputs/nope.toml
bad config-directory 'adir' md "${O[@]}" -c inputs/adir
bad config-invalid-toml 'bad_toml\.toml' md "${O[@]}" -c inputs/bad_toml.toml
bad threads-negative 'threads' md -o out.h5 --threads -1
bad print-config-bad-key 'system\.partcles' md --print-config --set system.partcles=1

# ---- initial state files -------------------------------------------------------------
init() { echo "system.initial=\"inputs/$1\""; }
bad initial-missing 'missing\.xyz' md "${O[@]}" --set "$(init missing.xyz)"
bad initial-directory 'adir' md "${O[@]}" --set "$(init adir)"
bad initial-garbage 'garbage\.txt' md "${O[@]}" --set "$(init garbage.txt)"
bad initial-empty 'empty\.xyz' md "${O[@]}" --set "$(init empty.xyz)"
bad initial-truncated-xyz 'truncated\.xyz' md "${O[@]}" --set "$(init truncated.xyz)"
bad initial-bad-number 'badnum\.xyz' md "${O[@]}" --set "$(init badnum.xyz)"
bad initial-bad-species 'badspecies\.xyz' md "${O[@]}" --set "$(init badspecies.xyz)"
bad initial-bad-lattice 'badlattice\.xyz' md "${O[@]}" --set "$(init badlattice.xyz)"
bad initial-no-pos 'nopos\.xyz' md "${O[@]}" --set "$(init nopos.xyz)"
bad initial-negative-radius 'negradius\.xyz' md "${O[@]}" --set "$(init negradius.xyz)"
bad initial-2d-in-3d 'good2d\.xyz' md "${O[@]}" --set "$(init good2d.xyz)"
bad initial-3d-in-2d 'good\.xyz' md "${O[@]}" --set system.dimension=2 --set "$(init good.xyz)"
# A granflow file decides its dimension (issue 26): only a given, disagreeing system.dimension is refused.
bad initial-2d-run-in-3d "system\.dimension = 3 but '.*run2d\.h5' holds a 2D state" md "${O[@]}" \
  --set "$(init run2d.h5)" --set system.dimension=3
bad initial-truncated-lammps 'truncated\.data' md "${O[@]}" --set "$(init truncated.data)"
bad initial-foreign-h5 'foreign\.h5' md "${O[@]}" --set "$(init foreign.h5)"
bad initial-truncated-h5 'truncated\.h5' md "${O[@]}" --set "$(init truncated.h5)"
if [ "$(id -u)" -eq 0 ]; then
  note "skipped the unreadable-initial-file case: running as root, which reads a chmod 000 file anyway"
else
  cp inputs/good.xyz inputs/unreadable.xyz
  chmod 000 inputs/unreadable.xyz
  bad initial-unreadable 'unreadable\.xyz' md "${O[@]}" --set "$(init unreadable.xyz)"
  chmod 644 inputs/unreadable.xyz
fi

# ---- outputs ------------------------------------------------------------------------
bad output-exists 'existing\.h5' md "${BASE[@]}" -o inputs/existing.h5
bad summary-exists 'existing\.json' md "${BASE[@]}" -o new.h5 --summary-json inputs/existing.json
bad resume-no-checkpoint 'checkpoint' md "${BASE[@]}" -o fresh.h5 --resume
bad resume-no-run-file 'orphan\.h5' md "${BASE[@]}" -o inputs/orphan.h5 --resume
bad resume-and-overwrite 'resume|overwrite' md "${BASE[@]}" -o inputs/existing.h5 --resume --overwrite
bad output-no-directory 'nodir' md "${BASE[@]}" -o nodir/out.h5
bad output-is-directory 'adir' md "${BASE[@]}" -o inputs/adir --overwrite

# ---- command line ---------------------------------------------------------------------
bad unknown-option 'bogus' md --bogus
bad unknown-option-export 'bogus' export inputs/existing.h5 -o x.xyz --bogus
bad unknown-mode 'bogus' bogus -o out.h5
bad no-mode 'mode|subcommand|command' 
bad option-missing-value 'threads' md -o out.h5 --threads
bad threads-not-int 'threads' md -o out.h5 --threads many

finish
