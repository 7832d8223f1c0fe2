"""The sweep workflow through a real one-node Slurm cluster on this machine: munged, slurmctld and
slurmd (Debian `munge` and `slurm-wlm`) started as root with a generated slurm.conf in a temporary
folder (no accounting: no slurmdbd), a tiny sweep (N = 256, two rates, strain 0.04 in two segments
each, a 0.5 s time limit per job so that segments are stopped by SIGTERM and continued by
Snakemake's retries, which the job step's Snakemake runs inside the same Slurm job) submitted with Snakemake's --slurm executor and
the profile's settings, its products checked, a second invocation found to do no work; the
daemons are stopped and the folder removed at the end. Where the daemons cannot run (not root, a
package missing, a daemon that does not start), it prints a SKIP line and exits with 77 (ctest's
SKIP_RETURN_CODE).

    check_sweep_slurm.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import glob
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checklist import digest, run, setup  # noqa: E402
from check_sweep import events, snakemake, write_sweep  # noqa: E402

SKIP = 77


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """munged, slurmctld and slurmd on localhost, everything under one temporary folder."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="dem-slurm-", dir="/tmp")
        self.pids = {}
        self.env = dict(os.environ)

    def path(self, *p):
        return os.path.join(self.dir, *p)

    def start(self):
        """None when up, else the reason it cannot run here."""
        if os.geteuid() != 0:
            return "not root (the daemons run as root here)"
        for exe in ("munged", "slurmctld", "slurmd", "sbatch", "scontrol", "srun"):
            if not shutil.which(exe) and not os.path.exists(f"/usr/sbin/{exe}"):
                return f"{exe} is not installed (scripts/install-deps.sh installs munge, slurm-wlm)"
        for d in ("state", "spool", "log", "munge"):
            os.makedirs(self.path(d))
        os.chmod(self.path("munge"), 0o700)
        key = self.path("munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        sock = self.path("munge", "munge.socket")
        r = run(["/usr/sbin/munged", "--force", f"--key-file={key}", f"--socket={sock}",
                 f"--pid-file={self.path('munge', 'munged.pid')}",
                 f"--log-file={self.path('log', 'munged.log')}",
                 f"--seed-file={self.path('munge', 'munged.seed')}"], timeout=30)
        if r.returncode != 0:
            return f"munged did not start: {(r.stderr or r.stdout).strip()[-300:]}"
        self.pids["munged"] = self.path("munge", "munged.pid")
        host = socket.gethostname().split(".")[0]
        cpus = os.cpu_count() or 1
        conf = self.path("slurm.conf")
        with open(conf, "w") as f:
            f.write(f"""ClusterName=demtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
StateSaveLocation={self.path('state')}
SlurmdSpoolDir={self.path('spool')}
SlurmctldPidFile={self.path('slurmctld.pid')}
SlurmdPidFile={self.path('slurmd.pid')}
SlurmctldLogFile={self.path('log', 'slurmctld.log')}
SlurmdLogFile={self.path('log', 'slurmd.log')}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=3600
KillWait=5
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=4000 State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
        self.env["SLURM_CONF"] = conf
        self.env.setdefault("USER", "root")
        os.environ["SLURM_CONF"] = conf
        os.environ.setdefault("USER", "root")
        for daemon, pid in (("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid")):
            r = run([f"/usr/sbin/{daemon}", "-f", conf] + (["-c"] if daemon == "slurmctld" else []),
                    timeout=60, env=self.env)
            if r.returncode != 0:
                return f"{daemon} did not start: {(r.stderr or r.stdout).strip()[-300:]}"
            self.pids[daemon] = self.path(pid)
        deadline = time.time() + 60
        while time.time() < deadline:
            s = run(["sinfo", "-h", "-o", "%T"], timeout=20, env=self.env)
            if s.returncode == 0 and s.stdout.strip() in ("idle", "mixed", "allocated"):
                return None
            time.sleep(1)
        logs = "".join(open(f).read()[-400:] for f in glob.glob(self.path("log", "slurm*.log")))
        return f"the node did not come up within 60 s ({s.stdout.strip() or s.stderr.strip()}): {logs}"

    def stop(self):
        if "slurmctld" in self.pids:  # this cluster's jobs (SLURM_CONF names it), then the daemons
            try:
                run(["scancel", "--full", "--user", self.env["USER"]], timeout=30, env=self.env)
                for _ in range(30):
                    q = run(["squeue", "-h"], timeout=30, env=self.env)
                    if q.returncode != 0 or not q.stdout.strip():
                        break
                    time.sleep(1)
            except subprocess.TimeoutExpired:
                pass
        for name in ("slurmd", "slurmctld", "munged"):
            pidfile = self.pids.get(name)
            if not pidfile or not os.path.exists(pidfile):
                continue
            try:
                pid = int(open(pidfile).read().split()[0])
                os.kill(pid, signal.SIGTERM)
                for _ in range(100):
                    os.kill(pid, 0)
                    time.sleep(0.1)
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, ValueError):
                pass
        shutil.rmtree(self.dir, ignore_errors=True)


def stop_on(sig, _frame):
    raise SystemExit(f"stopped by signal {sig}")  # so that the daemons are stopped (finally)


def main():
    t = setup(__doc__, "Sweep on Slurm", source=True)
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, stop_on)
    cluster = Cluster()
    try:
        why = cluster.start()
        if why:
            print(f"SKIP the Slurm sweep: {why}", flush=True)
            t.check.finish()
            return SKIP
        t.check(True, "a one-node Slurm cluster on localhost (munged, slurmctld, slurmd)")
        tools = os.path.join(t.build, "tools")
        results = os.path.join(t.work, "results")
        sweep = write_sweep(
            os.path.join(t.work, "tiny.yaml"), os.path.join(t.source, "workflow", "sweeps", "small.yaml"),
            name="tiny", bin=tools, results=results,
            # rate 2e-5: 400000 steps a segment, about 2.5 s on a fast core (N = 256 runs at
            # 1.6e8 particle-steps/s in cache), so that the 0.5 s limit stops each segment several
            # times. (At rate 1e-4, 80000 steps took about 0.5 s: whether a segment was stopped
            # was left to chance, and only the preparation was.)
            grid={"phi": [0.8], "attraction": [1.0e-3], "shear-rate": [2.0e-5, 5.0e-3], "N": 256, "seed": 1},
            run={"strain": 0.04, "window-start": 0.02, "window-end": 0.04, "sample-interval": 100},
            segment={"strain": 0.02, "hours": 0.1, "timeout": 0.5, "retries": 30},
            products=["stats", "table"])
        profile = os.path.join(t.source, "workflow", "profiles", "slurm")
        args = ["--profile", profile, "--default-resources", "slurm_partition=debug", "runtime=10",
                "mem_mb=500", "--jobs", "4", "--latency-wait", "10"]
        t0 = time.time()
        try:
            r = snakemake(t, sweep, *args, timeout=600)
        except subprocess.TimeoutExpired:
            r = subprocess.CompletedProcess([], 1, "", "timed out after 600 s")
        ok = t.check(r.returncode == 0, f"the tiny sweep through Slurm completes "
                                        f"({time.time() - t0:.0f} s)")
        if not ok:
            print((r.stdout + r.stderr)[-4000:])
        slurm_logs = glob.glob(".snakemake/slurm_logs/**/*.log", recursive=True)
        t.check(len(slurm_logs) >= 1 + 2 * 2 + 2, f"every job ran as a Slurm job "
                                                  f"({len(slurm_logs)} Slurm job logs)")
        runs = sorted(glob.glob(f"{results}/runs/*.h5"))
        stopped = [w for w in runs if any(e["kind"] == "stopped" and e["detail"].get("signal") == 15
                                          for e in events(t, w))]
        retried = [f for f in slurm_logs if "Trying to restart job" in open(f).read()]
        t.check(len(runs) == 2 and stopped and retried,
                f"two runs, {len(stopped)} of them stopped by the 0.5 s limit inside a Slurm job "
                f"and continued by Snakemake's retry of the job ({len(retried)} Slurm jobs retried)")
        table = open(f"{results}/table.csv").read().splitlines() if os.path.exists(f"{results}/table.csv") else []
        t.check(len(table) == 3 and all(l.split(",")[-1] != "" for l in table[1:]),
                "table.csv: two complete rows")
        stats = [json.load(open(f)) for f in glob.glob(f"{results}/stats/*.json")]
        t.check(len(stats) == 2, "the statistics of both points")
        before = {f: digest(f) for f in glob.glob(f"{results}/**/*", recursive=True)
                  if os.path.isfile(f) and not f.endswith(".log")}
        try:
            r2 = snakemake(t, sweep, *args, timeout=300)
        except subprocess.TimeoutExpired:
            r2 = subprocess.CompletedProcess([], 1, "", "timed out")
        t.check(r2.returncode == 0 and "Nothing to be done" in r2.stdout + r2.stderr
                and before == {f: digest(f) for f in before},
                "a second invocation submits nothing and changes nothing")
    finally:
        cluster.stop()
    t.check(not os.path.exists(cluster.dir), "daemons stopped, the cluster's folder removed")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
