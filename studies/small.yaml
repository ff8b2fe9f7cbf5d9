# A small 3D study that runs end to end in a few minutes on 2 cores:
#   snakemake -s workflow/Snakefile --configfile studies/small.yaml --cores 2
# -> results/small/report/index.html. Tiny boxes (N = 256 and 512, so fssa has
# two sizes), short strains, loose packing relaxation, AQS with 50 steps. The
# numbers are a smoke test of the pipeline, not physics.
name: small
dimension: 3
volume_fractions: [0.62, 0.66]
sizes: [256, 512]
seeds: [1, 2]
routes: [md, aqs]
rates: [1.0e-4, 1.0e-3]     # the first is the rate of the avalanche statistics
strain: 0.5
aqs_strain: 0.2
steady_strain: 0.1
threads: 1
set:
  packing.relax_kinetic_energy: 1.0e-4
md_set:
  output.sample_every: 10      # a dense U(t) for the MD energy drops
  output.snapshot_every: 0.05
aqs_set:
  aqs.strain_step: 4.0e-3
  aqs.snapshot_every: 5
analyze_args: ["--fit-k-max", "3"]   # the default fit range holds < 3 shells in these boxes
fssa_args: ["--bootstrap", "50"]
