#!/usr/bin/python3
"""Snakemake's --cluster-status for Slurm without accounting: prints running, success or failed
for a job id, from `scontrol show job` (which knows a job for MinJobAge seconds after it ends),
else `squeue`; a job neither knows any more is reported failed, and Snakemake runs it again,
which costs nothing for a finished segment (dem-sim finds the run at its target)."""
import re
import subprocess
import sys

jobid = sys.argv[1].split(";")[0]
RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "RESIZING",
           "SIGNALING", "STAGE_OUT", "PREEMPTED"}
try:
    out = subprocess.run(["scontrol", "show", "job", "-o", jobid], capture_output=True, text=True,
                         timeout=60).stdout
    m = re.search(r"JobState=(\w+)", out)
    if not m:
        out = subprocess.run(["squeue", "-h", "-j", jobid, "-o", "%T"], capture_output=True,
                             text=True, timeout=60).stdout.strip()
        state = out or "UNKNOWN"
    else:
        state = m.group(1)
except subprocess.TimeoutExpired:
    print("running")  # the controller is busy: ask again later
    sys.exit(0)
if state == "COMPLETED":
    print("success")
elif state in RUNNING:
    print("running")
else:
    print("failed")
