# The paper's full grid (attraction-torque-frictional-granular.tex, "Model and simulation"):
# N = 8192, f_c = a kn d0 with a in {0, 1e-5, 1e-4, 1e-3}, 0.730 <= phi <= 0.810 (steps of 0.01
# and the paper's 0.805), 5e-6 <= rate <= 5e-3. The paper names the rate range and the rates
# 5e-6, 1e-5, 1e-4, 2e-4, 1e-3, 5e-3 in its text, not every rate of its curves: this grid takes
# 1, 2, 5 per decade over the range (10 rates, 400 points). Strain 10, averages over 8 to 10
# (dem-sim's defaults), the paper's preparation (KE/N < 1e-8) and dt = 2.5e-3.
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/paper.yaml -n          # the jobs
#   snakemake -s workflow/Snakefile estimate --configfile workflow/sweeps/paper.yaml    # core-hours
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/paper.yaml --profile workflow/profiles/slurm
name: paper
grid:
  phi: [0.73, 0.74, 0.75, 0.76, 0.77, 0.78, 0.79, 0.80, 0.805, 0.81]
  attraction: [0, 1.0e-5, 1.0e-4, 1.0e-3]
  shear-rate: [5.0e-6, 1.0e-5, 2.0e-5, 5.0e-5, 1.0e-4, 2.0e-4, 5.0e-4, 1.0e-3, 2.0e-3, 5.0e-3]
  N: 8192
  seed: 1
run:
  strain: 10
  window-start: 8
  window-end: 10
  frame-strain: 0.05      # 41 frames (with their pairs) in the window, for dem-dist and dem-profile
  checkpoint-wall: 600
threads: 2                # OpenMP threads per job (two threads run N = 8192 at 87 % of twice one)
segment:
  hours: 4                # the wall time of one segment job: its strain is sized from `speed`
  retries: 5              # a segment stopped by its time limit is run again, continuing its file
