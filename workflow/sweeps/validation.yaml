# The part of the paper's grid this project's 2-core machine affords, for the reproduction table
# of docs/validation.md (the `validation` rule). N = 8192 throughout; strain 3 averaged over 1 to 3
# (a window of 2, as the paper's 8 to 10) from the affine start (shear-start affine: a start at
# rest shears in a band that outlives strain 10 even at rate 5e-3, docs/validation.md "The start
# of shear"). About 1.6 core-hours at the assumed speed. Three blocks:
#   - Bagnold: the dry system at phi 0.75, 0.77, 0.79 and rates 5e-4 to 5e-3;
#   - high rates: the cohesive systems at phi 0.75 and rates 2e-3, 5e-3 (the dry ones from above);
#   - high phi: every attraction at phi 0.80 and 0.81, rates 1e-3 and 5e-3.
# The collapse point (phi 0.75, a = 1e-3, rate 2e-4) is run apart, to strain 10 and from both
# starts (validation/shear-start/).
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/validation.yaml estimate
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/validation.yaml -j 2 validation
name: validation
grid:
  - phi: [0.75, 0.77, 0.79]
    attraction: [0]
    shear-rate: [5.0e-4, 1.0e-3, 2.0e-3, 5.0e-3]
  - phi: [0.75]
    attraction: [1.0e-5, 1.0e-4, 1.0e-3]
    shear-rate: [2.0e-3, 5.0e-3]
  - phi: [0.80, 0.81]
    attraction: [0, 1.0e-5, 1.0e-4, 1.0e-3]
    shear-rate: [1.0e-3, 5.0e-3]
run:
  strain: 3
  window-start: 1
  window-end: 3
  shear-start: affine
  frame-strain: 0.1       # 21 frames (with their pairs) in the window, for dem-dist and dem-profile
  checkpoint-wall: 600
threads: 1
segment:
  hours: 2
  retries: 5
products: [stats, dist, profile, table, figures]
