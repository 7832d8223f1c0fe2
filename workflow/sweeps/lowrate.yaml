# The paper's low-rate statements, as far as this 2-core machine affords them: rates 5e-5 and 1e-4
# (the paper's are at 5e-6), N = 1024 and 2048 side by side as the size check. N = 8192 would take
# 0.5 to 1.1 core-hours a point at strain 3 (6.6 for the 8 points; 4e8 steps a point at the
# paper's 5e-6 and strain 10: workflow/sweeps/paper.yaml, for a cluster). Strain 3 averaged over 1
# to 3 from the affine start, as the validation sweep; about 2.5 core-hours at the assumed speed.
# Two blocks, each at both sizes and both rates:
#   - phi 0.75, dry and a = 1e-3: z far apart, C_tau > 0 dry and < 0 cohesive, the attractive
#     share of sigma_xy;
#   - phi 0.805, dry and a = 1e-5: which branch the weakest attraction selects (z).
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/lowrate.yaml estimate
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/lowrate.yaml -j 2
name: lowrate
grid:
  - phi: [0.75]
    attraction: [0, 1.0e-3]
    shear-rate: [5.0e-5, 1.0e-4]
    N: [1024, 2048]
  - phi: [0.805]
    attraction: [0, 1.0e-5]
    shear-rate: [5.0e-5, 1.0e-4]
    N: [1024, 2048]
  - phi: [0.75]
    attraction: [0, 1.0e-3]
    shear-rate: [1.0e-4]
    N: [4096]
  - phi: [0.805]
    attraction: [0, 1.0e-5]
    shear-rate: [1.0e-4]
    N: [4096]
  - phi: [0.75]
    attraction: [0, 1.0e-3]
    shear-rate: [2.0e-5]
    N: [1024]
run:
  strain: 3
  window-start: 1
  window-end: 3
  shear-start: affine
  frame-strain: 0.1
  checkpoint-wall: 600
threads: 1
segment:
  hours: 2
  retries: 5
products: [stats, dist, profile, table]
