"""One job of the sweep: a preparation, or one segment of a point's shear run, run by dem-sim under
a wall-clock limit, so that no job outlives its batch allocation.

    segment.py prepare --bin DIR --work W.h5 --publish P.h5 --timeout S --threads T -- KEYS...
    segment.py shear   --bin DIR --work W.h5 --prepared P.h5 --strain S_k --stamp K.json
                       --timeout S --threads T [--segment k/K] -- KEYS...
    segment.py publish --work W.h5 --publish RUN.h5

A run file is worked on under work/ (W.h5), never under the name Snakemake declares: Snakemake
deletes a failed job's outputs, and the run file of a segment stopped by its time limit holds the
checkpoint the retry continues from.

prepare: `dem-sim KEYS --steps 0 --out W.h5` (the relaxation, then the prepared state at step 0
with its checkpoint), or `dem-sim --restart W.h5` when W.h5 exists (an interrupted relaxation
continues bit for bit; a finished one is `already complete`); then P.h5 is made a hard link of
W.h5, atomically.

shear: segment k of a point continues W.h5 to the total strain S_k, `dem-sim --restart W.h5
--strain S_k`; when W.h5 does not exist yet (segment 1), it branches from the prepared file's
checkpoint 0, `dem-sim --restart P.h5 --from-checkpoint 0 --out W.h5 --steps -1 --strain S_k
--change KEYS` (KEYS give the point's attraction and rate and the sweep's run keys). A segment
already at its target does no work (`already complete`). Then K.json is written (atomically).

The limit: after --timeout seconds dem-sim is sent SIGTERM; it finishes its step, writes a
checkpoint and exits with 143. So does a SIGTERM or SIGINT sent to this script (a batch system's
time limit, ^C): it is passed on and the checkpoint awaited. A stopped job exits with status 75
(EX_TEMPFAIL) and one line saying so; Snakemake's `retries` run it again, which continues the
same run file from that checkpoint, bit for bit. Any other failure of dem-sim is passed on as is.

publish: RUN.h5 becomes a hard link of W.h5 (the run's committed file; a later restart of W.h5,
to extend the run, commits a new file under W.h5 and leaves RUN.h5 as it was).
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

STOPPED = 75  # EX_TEMPFAIL: stopped with a checkpoint; run the job again to continue


def say(msg):
    print(f"segment.py: {msg}", flush=True)


def link_atomically(src, dst):
    os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
    tmp = f"{dst}.link-{os.getpid()}"
    if os.path.lexists(tmp):
        os.unlink(tmp)
    os.link(src, tmp)
    os.replace(tmp, dst)


def write_atomically(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def slurm_time_left():
    """Seconds left to this Slurm job (squeue's %L), or None outside Slurm or when unknown."""
    job = os.environ.get("SLURM_JOB_ID")
    if not job:
        return None
    try:
        out = subprocess.run(["squeue", "-h", "-j", job, "-o", "%L"], capture_output=True,
                             text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return None
    days, _, rest = out.rpartition("-")
    parts = rest.split(":")
    if not parts or not all(p.isdigit() for p in parts) or (days and not days.isdigit()):
        return None  # UNLIMITED, NOT_SET, INVALID
    seconds = 0
    for p in parts:
        seconds = 60 * seconds + int(p)
    return seconds + 86400 * int(days or 0)


def run_limited(cmd, timeout, grace):
    """Runs cmd; SIGTERM after `timeout` s (or when this process gets SIGTERM/SIGINT), SIGKILL
    `grace` s later. Returns (exit status, output text, why it was stopped or None)."""
    say("run: " + " ".join(cmd))
    left = slurm_time_left()
    if left is not None and left - grace < timeout:
        # A retry inside the same Slurm job (Snakemake's job step retries the rule) has only what
        # is left of the allocation: stop before Slurm's own SIGTERM and SIGKILL.
        timeout = max(1.0, left - grace)
        say(f"{left} s left to Slurm job {os.environ['SLURM_JOB_ID']}: time limit {timeout:g} s")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stopped = {"why": None}

    def forward(sig, _frame):
        stopped["why"] = stopped["why"] or f"signal {sig} to the job"
        try:
            proc.send_signal(signal.SIGTERM)
        except ProcessLookupError:
            pass

    old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT)}
    lines = []
    import threading

    def pump():
        for line in proc.stdout:
            lines.append(line)
            sys.stdout.write(line)
            sys.stdout.flush()

    reader = threading.Thread(target=pump, daemon=True)
    reader.start()
    deadline = time.monotonic() + timeout
    killed_at = None
    while proc.poll() is None:
        now = time.monotonic()
        if stopped["why"] is None and now >= deadline:
            stopped["why"] = f"its time limit of {timeout:g} s"
            say(f"time limit of {timeout:g} s reached: SIGTERM to dem-sim (it checkpoints)")
            proc.send_signal(signal.SIGTERM)
        if stopped["why"] is not None:
            killed_at = killed_at or now + grace
            if now >= killed_at:
                say(f"dem-sim did not stop within {grace:g} s of SIGTERM: SIGKILL (the run file "
                    "keeps its last committed checkpoint)")
                proc.kill()
        time.sleep(0.05)
    reader.join(timeout=5)
    for s, h in old.items():
        signal.signal(s, h)
    return proc.returncode, "".join(lines), stopped["why"]


def finish(code, why, what, work):
    """The job's exit status for dem-sim's `code`."""
    if code == 0:
        return 0
    if code in (128 + signal.SIGTERM, 128 + signal.SIGINT, 128 + signal.SIGKILL, -signal.SIGTERM,
                -signal.SIGINT, -signal.SIGKILL):
        # (negative: killed before its handlers were installed, or by SIGKILL after the grace)
        say(f"{what}: stopped by {why or 'a signal'} (dem-sim exit {code}); its checkpoint is in "
            f"{work}: run the job again (Snakemake retries it) to continue with --restart")
        return STOPPED
    say(f"{what}: dem-sim failed with exit status {code}")
    return code if 0 < code < 256 else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["prepare", "shear", "publish"])
    ap.add_argument("--bin", default="")
    ap.add_argument("--work", required=True)
    ap.add_argument("--publish")
    ap.add_argument("--prepared")
    ap.add_argument("--strain", type=float)
    ap.add_argument("--stamp")
    ap.add_argument("--segment", default="")
    ap.add_argument("--timeout", type=float, default=3600.0)
    ap.add_argument("--grace", type=float, default=120.0)
    ap.add_argument("--threads", type=int, default=1)
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    keys = argv[cut + 1:]
    sim = os.path.join(a.bin, "dem-sim") if a.bin else "dem-sim"
    work = a.work
    os.makedirs(os.path.dirname(os.path.abspath(work)), exist_ok=True)
    common = ["--threads", str(a.threads), "-q"]

    if a.mode == "publish":
        link_atomically(work, a.publish)
        say(f"{a.publish}: the run file of {work}")
        return 0

    if a.mode == "prepare":
        what = f"preparation {os.path.basename(a.publish)}"
        if os.path.exists(work):
            cmd = [sim, "--restart", work] + common
        else:
            cmd = [sim] + keys + ["--steps", "0", "--out", work] + common
        code, _, why = run_limited(cmd, a.timeout, a.grace)
        status = finish(code, why, what, work)
        if status == 0:
            link_atomically(work, a.publish)
        return status

    what = f"{os.path.basename(work)} segment {a.segment} (to strain {a.strain:g})"
    target = ["--strain", repr(a.strain)]
    if os.path.exists(work):
        cmd = [sim, "--restart", work] + target + common
    else:
        # A branch killed before its first commit leaves its working copy: start it afresh.
        partial = work + ".partial"
        if os.path.exists(partial):
            say(f"{partial}: a branch stopped before its first commit; removed, branching again")
            os.unlink(partial)
        cmd = ([sim, "--restart", a.prepared, "--from-checkpoint", "0", "--out", work,
                "--steps", "-1"] + target + ["--change"] + keys + common)
    code, out, why = run_limited(cmd, a.timeout, a.grace)
    status = finish(code, why, what, work)
    if status == 0:
        summary = [l.strip() for l in out.splitlines() if l.startswith(("shear:", "already complete"))]
        write_atomically(a.stamp, json.dumps({"run": work, "segment": a.segment,
                                              "strain_target": a.strain, "command": cmd,
                                              "summary": summary}, indent=1) + "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
