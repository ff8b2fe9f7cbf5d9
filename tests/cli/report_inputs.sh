# The smallest inputs that give a report with every figure and the answer
# table: md at two volume fractions, two rates and two sizes (N = 256, 512),
# an aqs run, their analyze outputs and an fssa output of both routes.
# Sourced after lib.sh (it uses expect_ok); used by tests/cli/test_report.sh
# and tests/browser/test_report.sh.
#   make_report_inputs DIR: writes them into DIR, sets REPORT_INPUTS to their
#   paths; returns 1 when a run fails.

REPORT_MD=(--set output.steady_strain=0.5 --set output.sample_every=10 --set output.snapshot_every=0.1
  --set shear.strain=1.2 --set packing.relax_kinetic_energy=1e-4 --threads 2 --quiet)
REPORT_AQS=(--set system.particles=256 --set aqs.strain_step=1e-3 --set output.steady_strain=0.01
  --set packing.relax_kinetic_energy=1e-4 --threads 2 --quiet)
# N = 256: its correlations are shorter than the default start, 2 d_m.
REPORT_ANA=(--fit-k-max 3 --threads 2 --quiet --xi-r-min 1.2)

make_report_inputs() {
  local dir=$1 ok=1
  mkdir -p "$dir" && pushd "$dir" >/dev/null || return 1
  expect_ok md1 md -o md_256_066.h5 --set system.particles=256 --set shear.rate=1e-3 "${REPORT_MD[@]}" || ok=0
  expect_ok md2 md -o md_256_062.h5 --set system.particles=256 --set system.volume_fraction=0.62 \
    --set shear.rate=1e-3 "${REPORT_MD[@]}" || ok=0
  expect_ok md3 md -o md_256_066_fast.h5 --set system.particles=256 --set shear.rate=3e-3 "${REPORT_MD[@]}" || ok=0
  expect_ok md4 md -o md_512_066.h5 --set system.particles=512 --set shear.rate=1e-3 "${REPORT_MD[@]}" || ok=0
  expect_ok aqs1 aqs -o aqs_256.h5 --set aqs.strain=0.05 "${REPORT_AQS[@]}" || ok=0
  expect_ok ana1 analyze md_256_066.h5 -o ana_066.h5 --from-strain 0.5 "${REPORT_ANA[@]}" || ok=0
  expect_ok ana2 analyze md_256_062.h5 -o ana_062.h5 --from-strain 0.5 "${REPORT_ANA[@]}" || ok=0
  expect_ok ana3 analyze aqs_256.h5 -o ana_aqs.h5 "${REPORT_ANA[@]}" || ok=0
  expect_ok fssa fssa md_256_066.h5 md_512_066.h5 aqs_256.h5 --steady-strain 0.01 --bootstrap 10 -o fssa.h5 \
    --analysis ana_066.h5 ana_aqs.h5 --quiet || ok=0
  popd >/dev/null || return 1
  REPORT_INPUTS=()
  local f
  for f in md_256_066 md_256_062 md_256_066_fast md_512_066 aqs_256 ana_066 ana_062 ana_aqs fssa; do
    REPORT_INPUTS+=("$dir/$f.h5")
  done
  [ "$ok" -eq 1 ]
}
