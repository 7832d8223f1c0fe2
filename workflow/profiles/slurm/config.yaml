# Snakemake 7 profile for a Slurm cluster (--slurm executor):
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/paper.yaml --profile workflow/profiles/slurm
# Each job is one sbatch submission. Per job, from the sweep file (workflow/Snakefile):
#   --time      resources.runtime = segment.hours x 60 minutes (a preparation or one segment)
#   --cpus-per-task  threads (the sweep's `threads`, dem-sim's OpenMP threads)
#   --mem       resources.mem_mb = 1.5 x (1330 B x N + 40 MB): 1330 B/particle is dem-sim's
#               measured peak (libdem/core/run_parameters.cpp), 40 MB the process and the run
#               file's buffers (48 MB peak RSS measured at N = 8192); 1.5 for the run file's
#               working copy and the allocator: 77 MB at N = 8192
# A segment stops itself (SIGTERM to dem-sim, checkpoint) at segment.timeout, 90 % of its hours
# by default, before Slurm's own limit; the job then fails with 75 and `retries` submits it again,
# continuing the same run file.
# Job states: sacct (needs accounting, slurmdbd); Snakemake 7.21 falls back to `scontrol show job`
# where sacct fails, which knows a job for MinJobAge seconds after it ends (default 300): on a
# cluster without accounting keep the status polls frequent, or use ../slurm-noacct.
slurm: true
jobs: 100                     # jobs queued or running at once
default-resources:
  - slurm_partition=compute   # your partition (sinfo -s)
  - runtime=30                # minutes, for the short jobs (stats, dist, profiles, table, figures)
  - mem_mb=2000
# - slurm_account=myproject   # where the cluster requires one
latency-wait: 60              # a shared filesystem's delay before outputs appear
rerun-incomplete: true
printshellcmds: true
keep-going: true              # one point's failure does not stop the others
max-status-checks-per-second: 1
