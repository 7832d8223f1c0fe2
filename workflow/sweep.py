"""A sweep file (YAML) read, checked and expanded into its grid points, their preparations and
their segments; the cost of the grid from the measured speed.

The Snakefile imports this module; it is also a command line:

    /usr/bin/python3 workflow/sweep.py check SWEEP.yaml      # one line: the grid's size, or the error
    /usr/bin/python3 workflow/sweep.py estimate SWEEP.yaml   # steps and core-hours per rate, in total
    /usr/bin/python3 workflow/sweep.py points SWEEP.yaml     # one line per point: name and keys

A bad sweep file (an unknown key, an empty grid, a value out of range, two points that would write
the same file) is one line `sweep: error: FILE: ...` and exit status 2, before anything runs.
"""
import math
import os
import shutil
import sys

import yaml

# Measured on this project's 2-core development machine (README "Sweeps"): dem-sim, N = 8192,
# phi = 0.80, a = 1e-3, rate = 1e-3, one thread, 8000 shear steps: 6.2e7 particle-steps per
# CPU-second (2.7e7 per wall second on a machine shared at load 10; docs/performance.md: 5.7e7 to
# 6.6e7 on a quiet one). The sweep assumes 5e7, 20 % below.
DEFAULT_SPEED = 5.0e7  # particle-steps per second per core
# The preparation of that packing took 524759 relaxation steps (KE/N < 1e-8).
RELAX_STEPS = 5.2e5
# libdem/core/run_parameters.cpp: peak memory of a run, measured at N = 524288.
BYTES_PER_PARTICLE = 1330.0
# What a run needs besides: the process, HDF5 and the run file's write buffers. Measured: a peak
# RSS of 48 MB for N = 8192 (its preparation and 4000 shear steps), 1330 B/particle being 11 MB.
BASE_BYTES = 40e6

GRID_KEYS = {"phi", "attraction", "shear-rate", "N", "seed"}
# dem-sim keys a sweep may set for every point (every stored scene key but the grid's, `steps`,
# `from-lammps` and the invocation keys `threads`, `out`): given to the preparation and to the
# point alike, so that each point holds the same parameters a fresh dem-sim run of it would.
RUN_KEYS = {
    "diameter-ratio", "relax-ke", "relax-drag", "relax-max-steps", "kn", "kt", "mu", "gamma-n",
    "shear-start", "strain", "dt", "skin", "overlap-guard", "sample-interval", "frame-interval",
    "frame-strain", "window-start", "window-end", "profile-bins", "checkpoint-interval",
    "checkpoint-strain", "checkpoint-wall",
}
SEGMENT_KEYS = {"hours", "strain", "timeout", "retries"}
PRODUCTS = ["stats", "dist", "profile", "table", "figures", "panels"]
TOP_KEYS = {"name", "results", "bin", "grid", "run", "threads", "segment", "speed", "preparation",
            "products", "description"}
PREPARATION = ("per-rate", "per-packing")


class SweepError(ValueError):
    pass


def _number(where, value, integer=False):
    """YAML 1.1 reads 1e-5 (no dot) as a string: numbers are taken from strings as well."""
    if isinstance(value, bool):
        raise SweepError(f"{where}: {value!r} is not a number")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SweepError(f"{where}: {value!r} is not a number") from None
    if not math.isfinite(x):
        raise SweepError(f"{where}: {value!r} is not a finite number")
    if integer:
        if x != int(x):
            raise SweepError(f"{where}: {value!r} is not an integer")
        return int(x)
    return x


def _list(where, value):
    values = value if isinstance(value, list) else [value]
    if not values:
        raise SweepError(f"{where}: empty list: the grid has no points")
    return values


def _check_keys(where, d, allowed):
    if not isinstance(d, dict):
        raise SweepError(f"{where or 'the sweep file'}: must be a mapping of keys")
    for k in d:
        if k not in allowed:
            raise SweepError(f"unknown key '{where + '.' if where else ''}{k}' (known: "
                             f"{', '.join(sorted(allowed))})")


def tag(x):
    """A value as it appears in a file name: %g (6 significant digits)."""
    return f"{x:g}"


class Sweep:
    """The checked sweep: `points` (name -> point dict), `preparations` (name -> dict), and the
    run keys, segment settings, products and paths."""

    def __init__(self, config, source="sweep", base=None):
        self.source = source
        try:
            self._read(config, base)
        except SweepError as e:
            raise SweepError(f"{source}: {e}") from None

    def _read(self, c, base):
        _check_keys("", c, TOP_KEYS)
        if "name" not in c or not isinstance(c["name"], str) or not c["name"].strip():
            raise SweepError("name: required, a word that names the sweep's results folder")
        self.name = c["name"]
        if "/" in self.name or self.name.startswith("."):
            raise SweepError(f"name: '{self.name}' must be a plain word (no '/')")
        self.results = str(c.get("results", os.path.join("results", self.name)))
        self.bin = find_bin(c.get("bin"), base)
        self.threads = _number("threads", c.get("threads", 1), integer=True)
        if self.threads < 1:
            raise SweepError(f"threads: {self.threads}: must be at least 1")
        self.speed = _number("speed", c.get("speed", DEFAULT_SPEED))
        if self.speed <= 0:
            raise SweepError(f"speed: {self.speed:g}: must be positive (particle-steps/s per core)")
        self.preparation = c.get("preparation", "per-rate")
        if self.preparation not in PREPARATION:
            raise SweepError(f"preparation: '{self.preparation}': use {' or '.join(PREPARATION)}")
        products = c.get("products", PRODUCTS)
        if not isinstance(products, list) or not products:
            raise SweepError("products: a non-empty list of " + ", ".join(PRODUCTS))
        for p in products:
            if p not in PRODUCTS:
                raise SweepError(f"products: unknown product '{p}' (known: {', '.join(PRODUCTS)})")
        self.products = list(products)

        run = c.get("run", {}) or {}
        _check_keys("run", run, RUN_KEYS)
        self.run = {}
        for k, v in run.items():
            if k == "shear-start":
                if v not in ("rest", "affine"):
                    raise SweepError(f"run.shear-start: '{v}': use rest or affine")
                self.run[k] = v
            elif k in ("relax-max-steps", "sample-interval", "frame-interval", "checkpoint-interval",
                       "profile-bins"):
                self.run[k] = _number(f"run.{k}", v, integer=True)
            else:
                self.run[k] = _number(f"run.{k}", v)
        self.strain = self.run.get("strain", 10.0)
        self.dt = self.run.get("dt", 2.5e-3)
        ws, we = self.run.get("window-start", 8.0), self.run.get("window-end", 10.0)
        if not self.strain > 0:
            raise SweepError(f"run.strain: {self.strain:g}: must be positive")
        if not 0 <= ws < we <= self.strain:
            raise SweepError(f"run.window-start, window-end: {ws:g}:{we:g}: must satisfy "
                             f"0 <= start < end <= strain ({self.strain:g})")
        if not self.dt > 0:
            raise SweepError(f"run.dt: {self.dt:g}: must be positive")
        self.window = (ws, we)

        seg = c.get("segment", {}) or {}
        _check_keys("segment", seg, SEGMENT_KEYS)
        self.segment_hours = _number("segment.hours", seg.get("hours", 4.0))
        if not self.segment_hours > 0:
            raise SweepError(f"segment.hours: {self.segment_hours:g}: must be positive")
        self.segment_strain = None
        if seg.get("strain") is not None:
            self.segment_strain = _number("segment.strain", seg["strain"])
            if not self.segment_strain > 0:
                raise SweepError(f"segment.strain: {self.segment_strain:g}: must be positive")
        # The segment's own time limit: dem-sim is sent SIGTERM then, checkpoints and stops, and
        # the job fails so that Snakemake retries it (--restart continues). Default: 90 % of the
        # segment's hours, leaving time for the checkpoint before a batch system's kill.
        self.segment_timeout = _number("segment.timeout",
                                       seg.get("timeout", 0.9 * 3600 * self.segment_hours))
        if not self.segment_timeout > 0:
            raise SweepError(f"segment.timeout: {self.segment_timeout:g}: must be positive seconds")
        self.retries = _number("segment.retries", seg.get("retries", 3), integer=True)
        if self.retries < 0:
            raise SweepError(f"segment.retries: {self.retries}: must be >= 0")

        grid = c.get("grid")
        if grid is None:
            raise SweepError("grid: required (phi, attraction, shear-rate; N and seed optional)")
        # A mapping is one Cartesian block; a list of mappings is the union of its blocks, for a
        # grid that is not a product (a validation's few rates at one phi, many at another).
        blocks = grid if isinstance(grid, list) else [grid]
        if not blocks:
            raise SweepError("grid: empty list: the grid has no points")
        self.points, self.preparations = {}, {}
        for i, block in enumerate(blocks):
            self._read_block(f"grid[{i}]" if isinstance(grid, list) else "grid", block)

    def _read_block(self, where, grid):
        _check_keys(where, grid, GRID_KEYS)
        for k in ("phi", "attraction", "shear-rate"):
            if k not in grid:
                raise SweepError(f"{where}.{k}: required")
        phis = [_number(f"{where}.phi", v) for v in _list(f"{where}.phi", grid["phi"])]
        attractions = [_number(f"{where}.attraction", v)
                       for v in _list(f"{where}.attraction", grid["attraction"])]
        rates = [_number(f"{where}.shear-rate", v)
                 for v in _list(f"{where}.shear-rate", grid["shear-rate"])]
        ns = [_number(f"{where}.N", v, integer=True) for v in _list(f"{where}.N", grid.get("N", 8192))]
        seeds = [_number(f"{where}.seed", v, integer=True)
                 for v in _list(f"{where}.seed", grid.get("seed", 1))]
        for x in phis:
            if not 0 < x < 1:
                raise SweepError(f"{where}.phi: {x:g} out of range: the packing fraction lies in (0, 1)")
        for x in rates:
            if not 0 < x <= 0.1:
                raise SweepError(f"{where}.shear-rate: {x:g} out of range: a sweep's rate lies in "
                                 "(0, 0.1] sqrt(kn/m0)")
        for x in attractions:
            if not 0 <= x <= 0.1:
                raise SweepError(f"{where}.attraction: {x:g} out of range: a lies in [0, 0.1]")
        for x in ns:
            if x < 2:
                raise SweepError(f"{where}.N: {x}: must be at least 2")
        for x in seeds:
            if x < 0:
                raise SweepError(f"{where}.seed: {x}: must be >= 0")
        for phi in phis:
            for a in attractions:
                for rate in rates:
                    for n in ns:
                        for seed in seeds:
                            self._add(phi, a, rate, n, seed)

    def _add(self, phi, a, rate, n, seed):
        name = f"phi{tag(phi)}_a{tag(a)}_rate{tag(rate)}_N{n}_seed{seed}"
        point = {"name": name, "phi": phi, "attraction": a, "shear-rate": rate, "N": n,
                 "seed": seed}
        if name in self.points:
            other = self.points[name]
            raise SweepError(
                f"grid: two points would write the same file {name}.h5: "
                f"(phi {other['phi']!r}, a {other['attraction']!r}, rate {other['shear-rate']!r}) and "
                f"(phi {phi!r}, a {a!r}, rate {rate!r}); list each point once (each value once, in one grid block)")
        prep_rate = rate if self.preparation == "per-rate" else None
        prep = f"phi{tag(phi)}_N{n}_seed{seed}" + (f"_rate{tag(rate)}" if prep_rate else "")
        point["preparation"] = prep
        point["steps"] = math.ceil(self.strain / (rate * self.dt) - 1e-9)
        point["segments"] = self.segment_targets(rate, n)
        self.points[name] = point
        self.preparations.setdefault(prep, {"name": prep, "phi": phi, "N": n, "seed": seed,
                                            "shear-rate": prep_rate})

    def segment_targets(self, rate, n):
        """The strain targets S_1 < ... < S_K = strain of a point's segments: each segment's steps
        fit its hours at the assumed speed (threads x speed), unless segment.strain is given."""
        if self.segment_strain is not None:
            per = self.segment_strain
        else:
            # 70 %: the speed assumes perfect thread scaling (2 threads: 87 % at N = 8192)
            steps = 0.7 * self.segment_hours * 3600 * self.speed * self.threads / n
            per = steps * rate * self.dt
        k = max(1, math.ceil(self.strain / per - 1e-9))
        return [float(f"{self.strain * (i + 1) / k:.12g}") for i in range(k)]

    # --- dem-sim command lines -----------------------------------------------------------------

    def run_args(self, leave_out=()):
        args = []
        for k in sorted(self.run):
            if k in leave_out:
                continue
            v = self.run[k]
            args += [f"--{k}", v if isinstance(v, str) else repr(v)]
        return args

    def memory_mb(self, n):
        """Memory to request for a run of n disks: 1330 B/particle plus the base, with 50 % more
        for the run file's working copy and the allocator."""
        return int(math.ceil(1.5 * (BYTES_PER_PARTICLE * n + BASE_BYTES) / 1e6))

    def runtime_minutes(self):
        return int(math.ceil(self.segment_hours * 60))

    # --- cost ------------------------------------------------------------------------------------

    def estimate(self, relax_steps=RELAX_STEPS):
        """Steps and core-hours: shear steps strain/(rate dt) per point, the preparations at
        `relax_steps` relaxation steps each, all at `speed` particle-steps/s per core."""
        rows, total_ps = {}, 0.0
        for p in self.points.values():
            ps = p["N"] * p["steps"]
            r = rows.setdefault(p["shear-rate"], [0, 0, 0.0])
            r[0] += 1
            r[1] = p["steps"]
            r[2] += ps
            total_ps += ps
        prep_ps = sum(q["N"] * relax_steps for q in self.preparations.values())
        return rows, total_ps, prep_ps


def find_bin(value, base=None):
    """The folder of the dem-* tools: the sweep's `bin`, else the folder of dem-sim on PATH, else
    ./build/tools (relative to `base`, the project's root)."""
    if value:
        return os.path.abspath(os.path.expanduser(str(value)))
    on_path = shutil.which("dem-sim")
    if on_path:
        return os.path.dirname(os.path.abspath(on_path))
    return os.path.abspath(os.path.join(base or os.getcwd(), "build", "tools"))


def load(path, overrides=None, base=None):
    with open(path) as f:
        try:
            config = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise SweepError(f"{path}: not YAML: {str(e).splitlines()[0]}") from None
    if config is None:
        config = {}
    if overrides:
        config.update(overrides)
    return Sweep(config, path, base)


def print_estimate(s, out=sys.stdout):
    rows, total, prep = s.estimate()
    core = 3600.0 * s.speed
    print(f"sweep {s.name}: {len(s.points)} points, {len(s.preparations)} preparations, "
          f"strain {s.strain:g}, window {s.window[0]:g}:{s.window[1]:g}, "
          f"speed {s.speed:.3g} particle-steps/s per core", file=out)
    print(f"{'rate':>8} {'points':>6} {'steps/point':>12} {'particle-steps':>15} {'core-hours':>11} "
          f"{'segments/point':>14}", file=out)
    for rate in sorted(rows):
        n, steps, ps = rows[rate]
        seg = len(next(p for p in s.points.values() if p["shear-rate"] == rate)["segments"])
        print(f"{rate:>8g} {n:>6} {steps:>12.4g} {ps:>15.4g} {ps / core:>11.4g} {seg:>14}", file=out)
    print(f"shear: {total:.4g} particle-steps = {total / core:.4g} core-hours; preparations "
          f"(5.2e5 relaxation steps each): {prep / core:.3g} core-hours; total "
          f"{(total + prep) / core:.4g} core-hours ({(total + prep) / core / 24 / 365:.3g} "
          f"core-years)", file=out)


def main(argv):
    if len(argv) != 3 or argv[1] not in ("check", "estimate", "points"):
        print(__doc__.strip().splitlines()[0])
        print("usage: sweep.py check|estimate|points SWEEP.yaml", file=sys.stderr)
        return 2
    base = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        s = load(argv[2], base=base)
    except (SweepError, OSError) as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return 2
    if argv[1] == "check":
        print(f"sweep {s.name}: {len(s.points)} points, {len(s.preparations)} preparations, "
              f"{sum(len(p['segments']) for p in s.points.values())} segments: ok")
    elif argv[1] == "estimate":
        print_estimate(s)
    else:
        for p in s.points.values():
            print(p["name"], p["preparation"], p["steps"], len(p["segments"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
