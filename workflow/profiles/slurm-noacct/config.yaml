# Snakemake 7 profile for a Slurm cluster without accounting (no slurmdbd, so no sacct): the
# generic cluster submission with a status command that asks scontrol, then squeue.
#   snakemake -s workflow/Snakefile --configfile workflow/sweeps/paper.yaml --profile workflow/profiles/slurm-noacct
# The resources are the same as in ../slurm/config.yaml (runtime from segment.hours, threads,
# mem_mb from 1330 B/particle).
cluster: "sbatch --parsable --partition={resources.slurm_partition} --time={resources.runtime} --cpus-per-task={threads} --mem={resources.mem_mb} --job-name=dem-{rule} --output=.snakemake/slurm_logs/{rule}-%j.log"
cluster-status: "workflow/profiles/slurm-noacct/status.py"
cluster-cancel: "scancel"
jobs: 100
default-resources:
  - slurm_partition=compute
  - runtime=30
  - mem_mb=2000
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
keep-going: true
max-status-checks-per-second: 1
