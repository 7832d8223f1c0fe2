# A laptop-sized sweep (about a minute on 2 cores): 256 disks, 2 phi x 2 attractions x 2 rates,
# strain 0.5 averaged over 0.25 to 0.5, each run in two chained segments. Far too small and short
# for physics; it runs every rule of the workflow.
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/small.yaml -j 2
name: small
grid:
  phi: [0.78, 0.80]
  attraction: [0, 1.0e-3]
  shear-rate: [1.0e-3, 5.0e-3]
  N: 256
  seed: 1
run:
  strain: 0.5
  window-start: 0.25
  window-end: 0.5
  sample-interval: 100
  frame-strain: 0.05
threads: 1
segment:
  strain: 0.25      # two segments per point
  hours: 0.25
