# The seed's 2D runs (docs/physics.md section 7): the 3D parameters at volume
# fractions around 2D jamming (~0.84), scanned from 0.82 to 0.90 in steps of
# 0.01, because the exponent of E(k) changes quickly with phi there; the
# report shows where it meets the seed's -2/5. A cluster-sized study:
#   snakemake -s workflow/Snakefile --configfile studies/seed_2d.yaml --jobs 50 \
#     --cluster "sbatch --cpus-per-task={threads} --time=48:00:00"
name: seed_2d
dimension: 2
volume_fractions: [0.82, 0.83, 0.84, 0.85, 0.86, 0.87, 0.88, 0.89, 0.90]
sizes: [1024, 4096, 16384, 65536]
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
