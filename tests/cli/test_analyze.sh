#!/usr/bin/env bash
# `granflow analyze`: a tiny MD run (3D and 2D) analysed end to end: the
# output paths users rely on, the summary keys, pooling of two inputs,
# --only, --keep-fields, and clean one-line errors with no output written.
. "$(dirname "$0")/lib.sh" "$@"

RUN=(--set system.particles=256 --set packing.relax_kinetic_energy=1e-4 --set shear.rate=1e-2
  --set md.steps=1500 --set output.snapshot_every=0.2 --threads 2 --quiet)
expect_ok md3 md "${RUN[@]}" -o run.h5 || finish
expect_ok md2 md "${RUN[@]}" --set system.dimension=2 --set system.volume_fraction=0.84 -o run2d.h5 || finish
# L ~ 7 here: the default fit range holds fewer than 3 shells, so widen it.
FIT=(--fit-k-max 5.3 --threads 2)

if expect_ok analyze3 analyze run.h5 "${FIT[@]}" --summary-json s.json --keep-fields; then
  check "default output next to the input" test -f run.analysis.h5
  check "progress on stderr" grep -q "analyze: snapshot" "$ERR"
  check "table of fitted numbers" grep -q "E(k) exponent beta" "$OUT"
  check "3D output layout and summary" /usr/bin/python3 - run.analysis.h5 s.json 3 <<'PY'
import h5py, json, sys, numpy as np
f = h5py.File(sys.argv[1]); s = json.load(open(sys.argv[2])); d = int(sys.argv[3])
for p in ["/analysis/spectrum/k", "/analysis/spectrum/e", "/analysis/spectrum/E", "/analysis/correlation/r",
          "/analysis/correlation/C", "/analysis/correlation/C_stderr", "/analysis/spectrum/k_mean",
          "/analysis/spectrum/wavevectors", "/analysis/spectrum/windows/exponent", "/analysis/spectrum/local_slope/slope",
          "/analysis/correlation/C_pair", "/analysis/correlation/C_field", "/analysis/pdf/du/x/pdf",
          "/analysis/pdf/omega/z/pdf", "/analysis/clusters/P", "/analysis/clusters/N_C", "/analysis/vorticity",
          "/analysis/fields/snapshot_00000/omega", "/analysis/fields/snapshot_00000/cluster_label",
          "/granflow/provenance/options"]:
    assert p in f, p
assert "units" in f["/analysis"].attrs
assert "exponent" in f["/analysis/spectrum"].attrs and "alpha" in f["/analysis/clusters"].attrs
keys = ["spectrum_exponent", "spectrum_exponent_stderr", "spectrum_exponent_shell_mean_k",
        "spectrum_exponent_shell_mean_k_stderr", "spectrum_exponent_shell_centre",
        "spectrum_exponent_shell_centre_stderr", "spectrum_fit_k_min", "spectrum_fit_k_max", "spectrum_windows",
        "xi_s", "xi_s_stderr", "xi_s_r_min", "xi_s_r_max", "xi_s_pair", "xi_s_field",
        "kurtosis_x", "kurtosis_y", "kurtosis_z", "cluster_alpha", "cluster_nu", "cluster_alpha_stderr",
        "cluster_nu_stderr", "cluster_fit_min_size", "cluster_ks_distance", "xi_c", "multiaxial_fraction",
        "snapshots", "seconds", "seconds_spectrum", "seconds_correlation", "seconds_vorticity", "seconds_clusters",
        "seconds_per_snapshot"]
assert sorted(keys) == sorted(s), sorted(s)
n = f["/analysis"].attrs["snapshots"]
assert s["snapshots"] == n == f["/analysis/spectrum/shell_count"].shape[0]
for part in ("spectrum", "correlation", "vorticity", "clusters"):  # the per-frame targets read these
    assert abs(s["seconds_per_snapshot"][part] - s["seconds_" + part] / n) <= 1e-12, part
assert np.isfinite(s["spectrum_exponent"]) and np.isfinite(s["kurtosis_x"])
assert np.isfinite(s["spectrum_exponent_shell_centre"]) and len(s["spectrum_windows"]) >= 1
assert f["/analysis"].attrs["mean_diameter"] == 1.2
assert abs(f["/analysis/spectrum/exponent"] if False else f["/analysis/spectrum"].attrs["exponent"] - s["spectrum_exponent"]) < 1e-12
assert f["/analysis/fields/snapshot_00000/omega"].shape == ((256, 3) if d == 3 else (256,))
PY
fi
if expect_ok analyze2 analyze run2d.h5 "${FIT[@]}" -o a2.h5 --summary-json s2.json; then
  check "2D: scalar vorticity, no kurtosis_z" /usr/bin/python3 -c '
import h5py, json
f = h5py.File("a2.h5"); s = json.load(open("s2.json"))
assert "/analysis/pdf/omega/z" in f and "/analysis/pdf/omega/x" not in f and "/analysis/pdf/du/z" not in f
assert s["kurtosis_z"] is None and s["kurtosis_x"] is not None'
fi
# Two inputs pool: the same file twice gives the same spectrum with twice the snapshots.
if expect_ok pooled analyze run.h5 run.h5 "${FIT[@]}" --only spectrum,correlation -o pooled.h5; then
  check "two inputs pool into one result" /usr/bin/python3 -c '
import h5py, numpy as np
a = h5py.File("run.analysis.h5"); b = h5py.File("pooled.h5")
assert b["/analysis"].attrs["snapshots"] == 2 * a["/analysis"].attrs["snapshots"]
assert np.allclose(a["/analysis/spectrum/e"][:], b["/analysis/spectrum/e"][:], rtol=1e-12)
assert "/analysis/clusters" not in b and "/analysis/pdf" not in b'
fi
if expect_ok window analyze run.h5 "${FIT[@]}" --from-strain 0.5 --to-strain 1.0 --only pdf -o window.h5; then
  check "strain window selects frames" /usr/bin/python3 -c '
import h5py
s = h5py.File("window.h5")["/analysis/snapshots/strain"][:]
assert len(s) > 0 and s.min() >= 0.5 and s.max() <= 1.0, s'
fi

expect_clean_error exists 'run\.analysis\.h5' analyze run.h5 "${FIT[@]}"
expect_clean_error no-frames 'run\.h5.*strain' analyze run.h5 "${FIT[@]}" --from-strain 50 -o x.h5
expect_clean_error few-shells 'fit-k' analyze run.h5 --threads 2 -o x.h5
expect_clean_error theta 'theta-c' analyze run.h5 "${FIT[@]}" --theta-c 3.5 -o x.h5
expect_clean_error theta0 'theta-c' analyze run.h5 "${FIT[@]}" --theta-c 0 -o x.h5
expect_clean_error only '--only.*bogus' analyze run.h5 "${FIT[@]}" --only spectrum,bogus -o x.h5
expect_clean_error missing 'nope\.h5' analyze nope.h5 -o x.h5
echo "not HDF5" >text.h5
expect_clean_error text 'text\.h5' analyze text.h5 -o x.h5
$CHECK make-foreign foreign.h5
expect_clean_error foreign 'foreign\.h5' analyze foreign.h5 -o x.h5
expect_clean_error mixed 'cannot pool' analyze run.h5 run2d.h5 "${FIT[@]}" -o x.h5
if expect_ok overwrite analyze run.h5 "${FIT[@]}" --overwrite --only spectrum; then
  check "--overwrite replaced the output" /usr/bin/python3 -c '
import h5py; assert "/analysis/clusters" not in h5py.File("run.analysis.h5")'
fi
finish
