#!/usr/bin/env python3
"""Exact restart, crash safety and the event log, as a user meets them.

* For dry, cohesive and sheared scenes: a 2000-step run and a 1000-step run restarted for 1000 more
  end in bit-identical positions, velocities, spins, forces, torques and contact springs (with 1
  and with 2 threads), and --verify reproduces every stored segment bit for bit, including a run
  checkpointed at every step (so every step right before and right after a list rebuild).
* A run killed with SIGKILL at random moments always restarts from its last checkpoint and ends
  bit-identical to the uninterrupted run; SIGTERM/SIGINT write a checkpoint and exit 128+signal.
* A restart that changes physics is refused unless recorded with --change; a full disk or an
  unwritable working copy is reported and the committed file is left exactly as it was.

Usage: check_restart.py BUILD_DIR [--workdir DIR] [--kills K]
"""
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import digest, run, setup  # noqa: E402


def final_state(path):
    """The last checkpoint's state and springs, and the last frame, as raw bytes."""
    with h5py.File(path, "r") as f:
        cp = f["checkpoints"]
        k = cp["step"].shape[0] - 1
        first, count = int(cp["contact_first"][k]), int(cp["contact_count"][k])
        return {
            "step": int(cp["step"][k]),
            "state": cp["state"][k].tobytes(),
            "contact_ids": cp["contact_ids"][first:first + count].tobytes(),
            "contact_springs": cp["contact_springs"][first:first + count].tobytes(),
            "frame_position": f["particles/all/position/value"][-1].tobytes(),
            "frame_velocity": f["particles/all/velocity/value"][-1].tobytes(),
            "frame_force": f["particles/all/force/value"][-1].tobytes(),
            "frame_omega": f["particles/all/omega/value"][-1].tobytes(),
            "frame_torque": f["particles/all/torque/value"][-1].tobytes(),
        }


def events(path, log):
    r = run([log, path, "--json"])
    return json.loads(r.stdout) if r.returncode == 0 else []


def main():
    t = setup(__doc__, "restart checks",
              lambda ap: ap.add_argument("--kills", type=int, default=4, help="SIGKILLs of the long run"))
    args, build, sim, log, check = t.args, t.build, t.sim, t.log, t.check

    base = ["--N", "200", "--phi", "0.80", "--relax-ke", "1e-6", "--sample-interval", "100",
            "--frame-interval", "500", "-q"]
    scenes = {
        "dry-sheared": ["--attraction", "0", "--shear-rate", "1e-2"],
        "cohesive-sheared": ["--attraction", "1e-3", "--shear-rate", "1e-2"],
        "cohesive-at-rest": ["--attraction", "1e-3", "--shear-rate", "0"],
    }
    # A relaxed start would barely move at rest: start that scene from a flowing state instead.
    r = run([sim] + base + ["--shear-rate", "2e-2", "--steps", "1500", "--out", "flowing.h5"])
    check(r.returncode == 0, "a flowing state to start from")
    run([os.path.join(build, "tools", "dem-export"), "flowing.h5", "--format", "lammps-data", "--out", "flowing.data"])

    for name, extra in scenes.items():
        start = ["--from-lammps", "flowing.data"] if name.endswith("at-rest") else []
        for threads in ("1", "2"):
            full, half = f"{name}-t{threads}-full.h5", f"{name}-t{threads}-half.h5"
            r1 = run([sim] + base + extra + start + ["--steps", "2000", "--threads", "1", "--out", full])
            r2 = run([sim] + base + extra + start + ["--steps", "1000", "--threads", threads, "--out", half])
            r3 = run([sim, "--restart", half, "--steps", "2000", "--threads", threads, "-q"])
            ok = all(x.returncode == 0 for x in (r1, r2, r3))
            check(ok, f"{name}: 2000 steps, and 1000 + restart for 1000 with {threads} thread(s), run")
            if ok:
                a, b = final_state(full), final_state(half)
                same = [k for k in a if a[k] == b[k]]
                check(len(same) == len(a) and a["step"] == 2000,
                      f"{name}: 1000+1000 (threads {threads}) is bit-identical to 2000 steps "
                      f"({len(same)}/{len(a)} fields identical)")
                h = run(["h5diff", full, half, "/checkpoints/state"])
                check(h.returncode == 0, f"{name}: h5diff finds the checkpoint states identical")
        r = run([sim, "--verify", f"{name}-t1-half.h5"])
        check(r.returncode == 0 and "0 differ" in r.stdout, f"{name}: --verify reproduces every segment ({r.stdout.strip().splitlines()[-1:]})")

    # Checkpoints on every step: every step right before and right after a list rebuild is a
    # restart point, and each must reproduce the next bit for bit.
    r = run([sim] + base + ["--attraction", "1e-3", "--shear-rate", "5e-2", "--steps", "150",
                            "--checkpoint-interval", "1", "--out", "every-step.h5"])
    v = run([sim, "--verify", "every-step.h5"])
    check(r.returncode == 0 and v.returncode == 0 and "150 segments verified, 0 differ" in v.stdout,
          f"a checkpoint at every one of 150 steps: each segment replays bit for bit ({v.stdout.strip().splitlines()[-1:]})")

    # A deliberately wrong replay must be caught: tamper with one stored velocity bit.
    shutil.copy("every-step.h5", "tampered.h5")
    with h5py.File("tampered.h5", "r+") as f:
        state = f["checkpoints/state"]
        row = state[75]
        row[3, 2] = np.nextafter(row[3, 2], np.inf)
        state[75] = row
    v = run([sim, "--verify", "tampered.h5"])
    check(v.returncode != 0 and "DIFFERS" in v.stdout and "vx" in v.stdout,
          "--verify reports a one-ulp change of one stored velocity")

    # SIGKILL at random moments; each time restart from the last checkpoint.
    # Start from a stored state, so that commits begin at once and every kill lands in the run.
    long = base + ["--from-lammps", "flowing.data", "--attraction", "1e-3", "--shear-rate", "1e-2",
                   "--steps", "40000"]
    r = run([sim] + long + ["--checkpoint-interval", "300", "--out", "uninterrupted.h5"])
    check(r.returncode == 0, "the uninterrupted reference run")
    rng = random.Random(7)
    target = "killed.h5"
    p = subprocess.Popen([sim] + long + ["--checkpoint-interval", "300", "--out", target],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # A restart logs its "restarted" event with its first commit; one killed before that leaves no
    # trace (the file is as of its last commit), so only restarts that committed are counted.
    kills = committed_restarts = 0
    restart_running, checkpoints_at_launch = False, 0

    def checkpoint_count():
        with h5py.File(target, "r") as f:
            return f["checkpoints/step"].shape[0]

    while kills < args.kills:
        time.sleep(rng.uniform(0.1, 0.5))
        if p.poll() is not None:
            break
        p.send_signal(signal.SIGKILL)
        p.wait()
        kills += 1
        if restart_running and checkpoint_count() > checkpoints_at_launch:
            committed_restarts += 1
        restart_running = False
        if not os.path.exists(target):
            # Killed before the first commit (during preparation): start again from scratch.
            p = subprocess.Popen([sim] + long + ["--checkpoint-interval", "300", "--out", target],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            continue
        with h5py.File(target, "r") as f:
            steps = f["checkpoints/step"][:]
            ok = f["particles/all/position/value"].shape[0] == f["checkpoints/frames"][-1]
        check(ok, f"after SIGKILL {kills} the file ends at its last checkpoint (step {steps[-1]})")
        checkpoints_at_launch = checkpoint_count()
        p = subprocess.Popen([sim, "--restart", target, "-q"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        restart_running = True
    p.wait()
    if restart_running and p.returncode == 0:
        committed_restarts += 1
    check(kills >= 2, f"the run was killed {kills} times (at least 2 needed for the test to mean something)")
    check(p.returncode == 0, f"the run finishes after {kills} SIGKILLs")
    if p.returncode == 0:
        a, b = final_state("uninterrupted.h5"), final_state(target)
        check(all(a[k] == b[k] for k in a), "the killed-and-restarted run is bit-identical to the uninterrupted one")
        with h5py.File("uninterrupted.h5", "r") as f, h5py.File(target, "r") as g:
            check(np.array_equal(f["observables/shear_stress/step"][:], g["observables/shear_stress/step"][:]) and
                  f["observables/shear_stress/value"][:].tobytes() == g["observables/shear_stress/value"][:].tobytes(),
                  "and its observable time series is the same, sample for sample")
        kinds = [e["kind"] for e in events(target, log)]
        check(kinds.count("restarted") == committed_restarts and kinds[-1] == "stopped",
              f"the event log records every restart that committed ({kinds.count('restarted')} of "
              f"{committed_restarts})")
    check(not os.path.exists(target + ".partial"), "no working copy is left behind")

    # SIGTERM and SIGINT: checkpoint, clean exit with 128 + signal; the restart continues exactly
    # (--verify replays the segment across the signal's checkpoint bit for bit).
    endless = [a for a in long if a != "40000"]
    endless[endless.index("--steps") + 1:endless.index("--steps") + 1] = ["100000000"]
    for sig in (signal.SIGTERM, signal.SIGINT):
        out = f"signalled-{sig.name}.h5"
        p = subprocess.Popen([sim] + endless + ["--checkpoint-interval", "1000", "--out", out],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        for _ in range(400):
            time.sleep(0.05)
            if os.path.exists(out):
                break
        time.sleep(0.5)
        p.send_signal(sig)
        stdout, _ = p.communicate()
        check(p.returncode == 128 + sig.value and "stopped by signal" in stdout,
              f"{sig.name}: exits with {128 + sig.value} after writing a checkpoint (got {p.returncode})")
        ev = events(out, log)
        check(ev and ev[-1]["kind"] == "stopped" and ev[-1]["detail"].get("reason") == "signal",
              f"{sig.name}: the event log ends with 'stopped' (signal)")
        with h5py.File(out, "r") as f:
            stopped_at = int(f["checkpoints/step"][-1])
        r = run([sim, "--restart", out, "--steps", str(stopped_at + 700), "-q"])
        v = run([sim, "--verify", out])
        check(r.returncode == 0 and v.returncode == 0 and "0 differ" in v.stdout,
              f"{sig.name}: stopped at step {stopped_at}; the restart continues and every segment replays bit for bit")

    # Restart refuses silent physics changes; --change records them.
    shutil.copy("uninterrupted.h5", "changed.h5")
    before = digest("changed.h5")
    r = run([sim, "--restart", "changed.h5", "--steps", "41000", "--shear-rate", "2e-2", "-q"])
    check(r.returncode != 0 and "shear-rate" in r.stderr and "--change" in r.stderr and digest("changed.h5") == before,
          "a restart with another shear rate is refused without --change, file untouched")
    r = run([sim, "--restart", "changed.h5", "--steps", "41000", "--N", "100", "--change", "-q"])
    check(r.returncode != 0 and "N" in r.stderr and digest("changed.h5") == before, "N can never change within a run")
    r = run([sim, "--restart", "changed.h5", "--steps", "41000", "--shear-rate", "2e-2", "--change", "-q"])
    ev = events("changed.h5", log)
    changed = [e for e in ev if e["kind"] == "parameter-changed" and e["detail"]["key"] == "shear-rate"]
    check(r.returncode == 0 and changed and changed[0]["detail"]["to"] == 0.02,
          "--change applies the new shear rate and records a parameter-changed event")
    v = run([sim, "--verify", "changed.h5"])
    check(v.returncode == 0 and "0 differ" in v.stdout, "--verify replays across the recorded rate change")
    with h5py.File("changed.h5", "r") as f:
        strain = f["observables/strain/value"][:]
        steps = f["observables/strain/step"][:]
        rate = np.diff(strain[-2:]) / np.diff(steps[-2:]) / 2.5e-3
        check(abs(rate[0] - 2e-2) < 1e-9, f"the strain grows at the new rate afterwards ({rate[0]:.6g})")

    r = run([sim, "--restart", "uninterrupted.h5", "-q"])
    check(r.returncode == 0 and "already complete" in r.stdout, "restarting a finished run does nothing")
    r = run([sim, "--restart", "uninterrupted.h5", "--from-checkpoint", "3", "--steps", "1200", "-q"])
    check(r.returncode != 0 and "--out" in r.stderr, "an earlier checkpoint continues only into a new file")
    r = run([sim, "--restart", "uninterrupted.h5", "--from-checkpoint", "3", "--steps", "1500", "--out", "branch.h5", "-q"])
    with h5py.File("uninterrupted.h5", "r") as f, h5py.File("branch.h5", "r") as g:
        k = list(f["checkpoints/step"][:]).index(1500)
        check(r.returncode == 0 and f["checkpoints/state"][k].tobytes() == g["checkpoints/state"][-1].tobytes(),
              "a branch from checkpoint 3 (step 900) reproduces the original at step 1500")

    # Faults: a full disk and an unwritable working copy leave the committed file intact.
    shutil.copy("every-step.h5", "full-disk.h5")
    size = os.path.getsize("full-disk.h5")

    def limit_file_size():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size + 20000, size + 20000))

    r = run([sim, "--restart", "full-disk.h5", "--steps", "400", "--checkpoint-interval", "0", "-q"],
            preexec_fn=limit_file_size)
    check(r.returncode != 0 and "full-disk.h5" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          f"a full disk is reported in one line: {r.stderr.strip()[:160]}")
    with h5py.File("every-step.h5", "r") as f, h5py.File("full-disk.h5", "r") as g:
        k = f["checkpoints/state"].shape[0]
        intact = (f["checkpoints/state"][:].tobytes() == g["checkpoints/state"][:k].tobytes() and
                  f["particles/all/position/value"][:].tobytes() == g["particles/all/position/value"][:].tobytes())
    check(intact and not os.path.exists("full-disk.h5.partial"),
          "after the full disk every checkpoint and frame is intact and no working copy remains")
    ev = events("full-disk.h5", log)
    check(ev and ev[-1]["kind"] == "stopped" and ev[-1]["detail"]["reason"] == "error",
          "the event log records the failed attempt ('stopped', reason 'error')")
    r = run([sim, "--restart", "full-disk.h5", "--steps", "200", "--from-checkpoint", "149", "--out", "after-full-disk.h5", "-q"])
    check(r.returncode == 0, "the last checkpoint before the full disk still restores")
    os.mkdir("blocked.h5.partial")
    shutil.copy("every-step.h5", "blocked.h5")
    os.makedirs("blocked.h5.partial/x")
    r = run([sim, "--restart", "blocked.h5", "--steps", "400", "-q"])
    check(r.returncode != 0 and "blocked.h5" in r.stderr and digest("blocked.h5") == digest("every-step.h5"),
          "an unwritable working copy is reported and the committed file is unchanged")
    r = run([sim] + base + ["--steps", "10", "--out", "/proc/no-such-dir/x.h5"])
    check(r.returncode != 0 and "/proc/no-such-dir/x.h5" in r.stderr, "an unwritable output path is reported")

    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
