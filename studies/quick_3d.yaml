# The study's question on this machine: does E(k) ~ k^(d - 1 - d_f) hold, by
# MD and by AQS, around 3D jamming (phi_c ~ 0.64)? Under an hour on 2 cores:
#   snakemake -s workflow/Snakefile --configfile studies/quick_3d.yaml --cores 2
# -> results/quick_3d/report/index.html, whose first table is the answer.
# MD: N = 1024 to 8192 at the seed's rate to strain 2, steady from 1, U every
# 10 steps for the energy drops. AQS: N = 1024 and 2048 (its cost grows with
# the events per unit strain, about N), refined events, steady from 0.2.
name: quick_3d
dimension: 3
volume_fractions: [0.62, 0.64, 0.66]
sizes: [1024, 2048, 4096, 8192]
aqs_sizes: [1024, 2048]
seeds: [1]
routes: [md, aqs]
rates: [2.5e-5]
strain: 2.0
steady_strain: 1.0
aqs_strain: 0.5
aqs_steady_strain: 0.2
threads: 2
md_set:
  output.sample_every: 10
  output.snapshot_every: 0.05
aqs_set:
  aqs.strain_step: 1.0e-3
  aqs.refine: true
  aqs.min_strain_step: 1.0e-5
  aqs.max_strain_step: 4.0e-3      # the adaptive step: elastic loading in moves of up to 4 steps, the same events (bench/RESULTS.md)
  aqs.snapshot_every: 20
fssa_args: ["--bootstrap", "100"]
