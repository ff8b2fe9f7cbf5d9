# The seed's 3D runs (docs/physics.md section 7): N up to 65536 with the
# finite-size checks, phi = 0.60 ... 0.66 across jamming (phi_c ~ 0.64),
# gammadot t0 = 2.5e-5 for the avalanche statistics and the spectra, flow
# curves up to 1e-3, steady state gamma > 1, theta_c = pi/6 (analyze's
# default). A cluster-sized study:
#   snakemake -s workflow/Snakefile --configfile studies/seed_3d.yaml --jobs 50 \
#     --cluster "sbatch --cpus-per-task={threads} --time=48:00:00"
name: seed_3d
dimension: 3
volume_fractions: [0.60, 0.61, 0.62, 0.63, 0.64, 0.65, 0.66]
sizes: [1024, 3456, 8192, 16000, 65536]
seeds: [1, 2, 3]
routes: [md, aqs]
rates: [2.5e-5, 5.0e-5, 1.0e-4, 2.5e-4, 5.0e-4, 1.0e-3]
strain: 2.0
aqs_strain: 2.0
steady_strain: 1.0
threads: 8
md_set:
  output.sample_every: 20
  output.snapshot_every: 0.02
aqs_set:
  aqs.strain_step: 1.0e-4
  aqs.refine: true             # one event = one instability (docs/physics.md 6); the step grows back after it
  aqs.min_strain_step: 1.0e-6
  aqs.max_strain_step: 4.0e-4      # the adaptive step: elastic loading in moves of up to 4 steps, the same events (bench/RESULTS.md)
  aqs.snapshot_every: 200
