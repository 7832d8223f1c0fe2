#!/usr/bin/env python3
"""Check dem-sim run files against the written schema, schemas/run-file.md.

Runs BUILD_DIR/tools/dem-sim on two tiny scenes (a prepared system read from a scene file, and a
run started from a LAMMPS data file that dem-export wrote from the first run), then walks each
produced file with h5py and checks

  (a) every group, dataset and attribute in the file is listed in the spec,
  (b) every entry listed in the spec is in the file (respecting the Presence column),
  (c) kinds, HDF5 types and shapes match the spec (T and N resolved from the file; T dimensions
      must be extendible, all others fixed),
  (d) /h5md@version is [1, 1] and /h5md/modules/dem2d@version is [1, 0],
  (e) the conventions the spec states (ascending ids, z = 0, triclinic edges rows, wrapped
      Lees-Edwards offset, identical step/time across elements, time = step * dt, frame and
      sample schedule, ...),
  (f) the reader (dem-export) reads the file, accepts another minor version and rejects another
      major version with a message naming both versions.

Prints one line per mismatch and exits 1 if there is any; the last line reads
'schema check: N entries, M mismatches'.

Usage: check_schema.py BUILD_DIR [--workdir DIR] [--spec SPEC.md] [--file RUN.h5 ...]
  --workdir  where the run files go (default: a temporary directory, removed unless a check fails)
  --spec  the specification to check against (default: schemas/run-file.md of this checkout)
  --file  check these existing run files instead of running dem-sim (skips (f) and the
          scene-text check)
Needs numpy and h5py: run it with the system Python (/usr/bin/python3).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SPEC = os.path.normpath(os.path.join(HERE, "..", "..", "schemas", "run-file.md"))

H5MD_VERSION = [1, 1]
SCHEMA_VERSION = [1, 0]
LEES_EDWARDS_VERSION = [1, 0]

KINDS = {"group", "dataset", "attribute"}
TYPES = {"-", "int32", "int64", "float64", "string"}
PRESENCES = {"always", "prepared"}
SHAPE_RE = re.compile(r"^\((?:[0-9]+|T|N)(?:,(?:[0-9]+|T|N))*\)$")
PATH_RE = re.compile(r"^`(/[^`]*)`$")
COLUMNS = ["path", "kind", "type", "shape", "units", "default", "since", "presence", "description"]

SCENE = """# tiny scene for tests/schema/check_schema.py
N = 64
phi = 0.8
attraction = 1e-3
shear-rate = 1e-2
relax-ke = 1e-4
"""


# ------------------------------------------------------------------------------------------ spec
def parse_spec(path):
    """{path: entry} from the table rows of the spec; a list of problems with the spec itself."""
    entries, problems = {}, []
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for lineno, line in enumerate(lines, 1):
        if not line.startswith("| "):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        m = PATH_RE.match(cells[0]) if cells else None
        if not m:
            continue  # header, separator or legend row
        where = f"{os.path.basename(path)}:{lineno}"
        if len(cells) != len(COLUMNS):
            problems.append(f"spec {where}: {len(cells)} columns, expected {len(COLUMNS)}: {line[:80]}")
            continue
        e = dict(zip(COLUMNS, cells))
        e["path"] = m.group(1)
        e["line"] = where
        bad = []
        if e["kind"] not in KINDS:
            bad.append(f"kind '{e['kind']}'")
        if e["type"] not in TYPES or (e["kind"] == "group") != (e["type"] == "-"):
            bad.append(f"type '{e['type']}' for a {e['kind']}")
        if e["kind"] == "group":
            if e["shape"] != "-":
                bad.append(f"shape '{e['shape']}' for a group")
        elif e["shape"] != "scalar" and not SHAPE_RE.match(e["shape"]):
            bad.append(f"shape '{e['shape']}'")
        if not re.match(r"^[0-9]+\.[0-9]+$", e["since"]):
            bad.append(f"since '{e['since']}'")
        if e["presence"] not in PRESENCES:
            bad.append(f"presence '{e['presence']}'")
        if ("@" in e["path"]) != (e["kind"] == "attribute"):
            bad.append("attribute paths (and only they) contain '@'")
        if bad:
            problems.append(f"spec {where}: {e['path']}: bad " + ", ".join(bad))
            continue
        if e["path"] in entries:
            problems.append(f"spec {where}: {e['path']} listed twice (first at {entries[e['path']]['line']})")
            continue
        entries[e["path"]] = e
    if not entries:
        problems.append(f"spec {path}: no table rows found")
    return entries, problems


# ------------------------------------------------------------------------------------------ file
def walk(f):
    """{path: (kind, object or (parent, attribute name))} of every link and attribute in the file.

    Walks links (not objects), so a hard-linked dataset appears under each of its paths."""
    found = {}

    def add_attrs(path, obj):
        for name in obj.attrs.keys():
            found[f"{path}@{name}"] = ("attribute", (obj, name))

    def visit(path, group):
        found[path] = ("group", group)
        add_attrs(path, group)
        for name in group.keys():
            child = (path.rstrip("/") + "/" + name)
            link = group.get(name, getlink=True)
            if not isinstance(link, h5py.HardLink):
                found[child] = (type(link).__name__, None)
                continue
            obj = group[name]
            if isinstance(obj, h5py.Group):
                visit(child, obj)
            elif isinstance(obj, h5py.Dataset):
                found[child] = ("dataset", obj)
                add_attrs(child, obj)
            else:
                found[child] = (type(obj).__name__, None)

    visit("/", f)
    return found


def describe_type(tid):
    """The spec's name of an HDF5 datatype, or a descriptive string for anything else."""
    le = h5py.h5t.ORDER_LE
    if isinstance(tid, h5py.h5t.TypeIntegerID):
        signed = tid.get_sign() == h5py.h5t.SGN_2
        name = f"{'int' if signed else 'uint'}{8 * tid.get_size()}"
        return name if tid.get_order() == le else name + " (big-endian)"
    if isinstance(tid, h5py.h5t.TypeFloatID):
        name = f"float{8 * tid.get_size()}"
        return name if tid.get_order() == le else name + " (big-endian)"
    if isinstance(tid, h5py.h5t.TypeStringID):
        if tid.is_variable_str():
            return "variable-length string"
        extra = []
        if tid.get_cset() != h5py.h5t.CSET_UTF8:
            extra.append("ASCII")
        if tid.get_strpad() != h5py.h5t.STR_NULLTERM:
            extra.append("not NUL-terminated")
        return "string" if not extra else "string (" + ", ".join(extra) + ")"
    return type(tid).__name__


def describe_space(space):
    """('scalar', None, None) or ('simple', dims, maxdims) or (other, None, None)."""
    kind = space.get_simple_extent_type()
    if kind == h5py.h5s.SCALAR:
        return "scalar", None, None
    if kind == h5py.h5s.SIMPLE:
        dims, maxdims = space.get_simple_extent_dims(), space.get_simple_extent_dims(maxdims=True)
        return "simple", tuple(int(d) for d in dims), tuple(maxdims)
    return "null", None, None


def type_and_space(kind, ref):
    if kind == "dataset":
        return ref.id.get_type(), ref.id.get_space()
    obj, name = ref
    aid = obj.attrs.get_id(name)
    return aid.get_type(), aid.get_space()


def area_of(path):
    return "observables" if path.startswith("/observables") else "particles"


def length_of(f, path):
    try:
        d = f[path]
        return int(d.shape[0]) if isinstance(d, h5py.Dataset) and d.shape else None
    except (KeyError, TypeError):
        return None


def read_attr(f, path, name, default=None):
    try:
        v = f[path].attrs[name]
    except KeyError:
        return default
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind == "S":
        return [x.decode("utf-8") for x in v]
    return v


class Report:
    def __init__(self, label):
        self.label = label
        self.problems = []

    def __call__(self, message):
        self.problems.append(message)
        print(f"{self.label}: {message}")


# ------------------------------------------------------------------------------ schema checks
def check_schema(f, spec, report):
    """(a)-(d)."""
    found = walk(f)
    version = read_attr(f, "/h5md/modules/dem2d", "version")
    file_minor = int(version[1]) if version is not None and len(version) == 2 else SCHEMA_VERSION[1]
    from_lammps = read_attr(f, "/parameters", "from-lammps", "")
    prepared = from_lammps == ""

    dims = {"N": length_of(f, "/particles/all/id")}
    t_ref = {"particles": "/particles/all/position/step", "observables": "/observables/strain/step"}
    t_len = {a: length_of(f, p) for a, p in t_ref.items()}
    for a, p in t_ref.items():  # fall back to any step dataset of the area
        if t_len[a] is None:
            t_len[a] = next((length_of(f, q) for q in sorted(found) if area_of(q) == a and q.endswith("/step")
                             and found[q][0] == "dataset"), None)

    # (a) everything in the file is specified
    for path in sorted(found):
        if path not in spec:
            report(f"{path}: {found[path][0]} in the file but not in the spec")

    # (b) everything specified is in the file
    for path, e in spec.items():
        if path in found:
            if e["presence"] == "prepared" and not prepared:
                report(f"{path}: present although the run started from LAMMPS data (Presence: prepared)")
            continue
        major, minor = (int(x) for x in e["since"].split("."))
        required = (major == SCHEMA_VERSION[0] and minor <= file_minor) and (e["presence"] == "always" or prepared)
        if required:
            report(f"{path}: {e['kind']} in the spec ({e['line']}) but missing from the file")

    # (c) kinds, types, shapes
    for path, e in spec.items():
        if path not in found:
            continue
        kind, ref = found[path]
        if kind != e["kind"]:
            report(f"{path}: is a {kind}, spec says {e['kind']}")
            continue
        if kind == "group":
            continue
        tid, space = type_and_space(kind, ref)
        t = describe_type(tid)
        if t != e["type"]:
            report(f"{path}: type {t}, spec says {e['type']}")
        sk, shape, maxshape = describe_space(space)
        if e["shape"] == "scalar":
            if sk != "scalar":
                report(f"{path}: shape {shape if sk == 'simple' else sk}, spec says scalar")
            continue
        if sk != "simple":
            report(f"{path}: {sk} dataspace, spec says {e['shape']}")
            continue
        want = e["shape"][1:-1].split(",")
        if len(want) != len(shape):
            report(f"{path}: rank {len(shape)} shape {shape}, spec says {e['shape']}")
            continue
        for k, (w, got) in enumerate(zip(want, shape)):
            if w == "T":
                n = t_len[area_of(path)]
            elif w == "N":
                n = dims["N"]
            else:
                n = int(w)
            if n is None:
                report(f"{path}: cannot resolve {w} of spec shape {e['shape']} (reference dataset missing)")
                break
            if got != n:
                report(f"{path}: shape {shape}, spec says {e['shape']} = dimension {k} should be {n} ({w})")
                break
            if kind == "dataset":
                extendible = maxshape[k] == h5py.h5s.UNLIMITED
                if w == "T" and not extendible:
                    report(f"{path}: dimension {k} (T) is not extendible (maxshape {maxshape})")
                if w != "T" and maxshape[k] != got:
                    report(f"{path}: fixed dimension {k} has maxshape {maxshape[k]}, expected {got}")

    # (d) versions
    for obj, want in (("/h5md", H5MD_VERSION), ("/h5md/modules/dem2d", SCHEMA_VERSION)):
        v = read_attr(f, obj, "version")
        if v is None or list(np.asarray(v).ravel()) != want:
            report(f"{obj}@version is {None if v is None else list(np.asarray(v).ravel())}, expected {want}")
    return found


# ------------------------------------------------------------------------ convention checks
def check_conventions(f, report, scene_text=None):
    """(e): the value-level conventions the spec states. Silently skips what (a)-(c) already
    reported as missing."""
    def get(path):
        try:
            obj = f[path]
            return obj[()] if isinstance(obj, h5py.Dataset) else None
        except KeyError:
            return None

    P = "/particles/all"
    ids = get(P + "/id")
    if ids is not None and len(ids) > 1 and not np.all(np.diff(ids) > 0):
        report(f"{P}/id: not strictly ascending")
    if read_attr(f, P + "/box", "dimension") not in (None, 3):
        report(f"{P}/box@dimension is {read_attr(f, P + '/box', 'dimension')}, expected 3")
    boundary = read_attr(f, P + "/box", "boundary")
    if boundary is not None and list(boundary) != ["periodic", "periodic", "none"]:
        report(f"{P}/box@boundary is {boundary}, expected ['periodic', 'periodic', 'none']")
    if read_attr(f, "/h5md/creator", "name") not in (None, "dem2d"):
        report(f"/h5md/creator@name is {read_attr(f, '/h5md/creator', 'name')!r}, expected 'dem2d'")
    v = read_attr(f, "/h5md/modules/lees_edwards", "version")
    if v is not None and list(np.asarray(v).ravel()) != LEES_EDWARDS_VERSION:
        report(f"/h5md/modules/lees_edwards@version is {list(v)}, expected {LEES_EDWARDS_VERSION}")
    le = P + "/box/lees_edwards"
    for name, want in (("shear_direction", 0), ("shear_plane_normal", 1)):
        got = read_attr(f, le, name)
        if got is not None and got != want:
            report(f"{le}@{name} is {got}, expected {want}")

    dt = read_attr(f, "/parameters", "dt")
    rate = read_attr(f, "/parameters", "shear-rate")
    target = read_attr(f, "/parameters", "target-steps")
    frame_interval = read_attr(f, "/parameters", "frame-interval")
    sample_interval = read_attr(f, "/parameters", "sample-interval")

    # identical step/time within each area; time = step * dt
    def elements(root):
        out = []
        if root in f:
            f[root].visititems(lambda name, obj: out.append(root + "/" + name)
                               if isinstance(obj, h5py.Group) and "step" in obj and "value" in obj else None)
        return sorted(out)

    schedules = {}
    for area, ref in (("particles", P + "/position"), ("observables", "/observables/strain")):
        step_ref, time_ref = get(ref + "/step"), get(ref + "/time")
        if step_ref is None:
            continue
        schedules[area] = step_ref
        if len(step_ref) > 1 and not np.all(np.diff(step_ref) > 0):
            report(f"{ref}/step: not strictly increasing")
        if time_ref is not None and dt is not None and not np.array_equal(time_ref, step_ref.astype(np.float64) * dt):
            report(f"{ref}/time: differs from step * dt")
        for el in elements(P if area == "particles" else "/observables"):
            for d, want in (("step", step_ref), ("time", time_ref)):
                got = get(el + "/" + d)
                if got is not None and want is not None and not np.array_equal(got, want):
                    report(f"{el}/{d}: differs from {ref}/{d}")
            value = get(el + "/value")
            if value is not None and len(value) != len(step_ref):
                report(f"{el}/value: {len(value)} rows, {ref}/step has {len(step_ref)}")

    # frame and sample schedules
    if target is not None and frame_interval is not None and "particles" in schedules:
        want = {0, int(target)} | ({s for s in range(0, int(target) + 1, int(frame_interval))}
                                   if frame_interval > 0 else set())
        got = [int(s) for s in schedules["particles"]]
        if got != sorted(want):
            report(f"{P}/position/step is {got[:8]}..., expected frames at {sorted(want)[:8]}...")
        if sample_interval is not None and "observables" in schedules:
            want_s = sorted(want | set(range(0, int(target) + 1, int(sample_interval))))
            got_s = [int(s) for s in schedules["observables"]]
            if got_s != want_s:
                report(f"/observables/strain/step is {got_s[:8]}..., expected samples at {want_s[:8]}...")

    # 2D embedding, primary cell, triclinic edges, Lees-Edwards offset
    for name in ("position", "velocity", "force"):
        val = get(f"{P}/{name}/value")
        if val is not None and val.ndim == 3 and val.shape[2] == 3 and np.any(val[:, :, 2] != 0.0):
            report(f"{P}/{name}/value: z component not exactly 0")
    edges = get(P + "/box/edges/value")
    offset = get(le + "/offset/value")
    shear_velocity = get(le + "/shear_velocity/value")
    if edges is not None and edges.ndim == 3 and edges.shape[1:] == (3, 3):
        lx, ly = edges[:, 0, 0], edges[:, 1, 1]
        if not (np.all(lx > 0) and np.all(ly > 0)):
            report(f"{P}/box/edges/value: Lx or Ly not positive")
        if np.any(lx != lx[0]) or np.any(ly != ly[0]):
            report(f"{P}/box/edges/value: Lx or Ly changes during the run")
        mask = np.ones((3, 3), bool)
        mask[0, 0] = mask[1, 1] = mask[1, 0] = mask[2, 2] = False
        if np.any(edges[:, mask] != 0.0) or np.any(edges[:, 2, 2] != 1.0):
            report(f"{P}/box/edges/value: rows are not a=(Lx,0,0), b=(offset,Ly,0), c=(0,0,1)")
        if offset is not None and offset.shape == lx.shape:
            if not np.array_equal(edges[:, 1, 0], offset):
                report(f"{P}/box/edges/value: b_x differs from {le}/offset/value")
            if np.any(offset < 0.0) or np.any(offset >= lx):
                report(f"{le}/offset/value: not wrapped into [0, Lx)")
        if shear_velocity is not None and rate is not None and shear_velocity.shape == ly.shape:
            if not np.allclose(shear_velocity, rate * ly, rtol=1e-14, atol=0.0):
                report(f"{le}/shear_velocity/value: differs from shear-rate * Ly")
        pos = get(P + "/position/value")
        ox, oy = read_attr(f, P + "/box", "origin_x"), read_attr(f, P + "/box", "origin_y")
        if pos is not None and ox is not None and oy is not None and pos.ndim == 3 and len(pos) == len(lx):
            x, y = pos[:, :, 0], pos[:, :, 1]
            inside = (x >= ox) & (x < ox + lx[:, None]) & (y >= oy) & (y < oy + ly[:, None])
            if not np.all(inside):
                report(f"{P}/position/value: {int(np.sum(~inside))} positions outside the primary cell")

    # parameters and scene
    n = read_attr(f, "/parameters", "N")
    if ids is not None and n is not None and read_attr(f, "/parameters", "from-lammps", "") == "" and n != len(ids):
        report(f"/parameters@N is {n} but /particles/all/id has {len(ids)} entries")
    if scene_text is not None:
        scene = get("/parameters/scene")
        if scene is not None:
            scene = scene.decode("utf-8") if isinstance(scene, bytes) else str(scene)
            if scene != scene_text:
                report("/parameters/scene: differs from the scene file given to dem-sim")


# ------------------------------------------------------------------------------ reader checks
def check_reader(export, path, workdir, report):
    """(f): the reader accepts the file and any minor of its major, and rejects another major."""
    def export_frame(p):
        return subprocess.run([export, p, "--frame", "0"], capture_output=True, text=True)

    r = export_frame(path)
    if r.returncode != 0:
        report(f"dem-export cannot read the file: {r.stderr.strip()}")
        return
    for version, accept in (([SCHEMA_VERSION[0], SCHEMA_VERSION[1] + 7], True),
                            ([SCHEMA_VERSION[0] + 1, 0], False)):
        copy = os.path.join(workdir, f"version-{version[0]}.{version[1]}.h5")
        shutil.copyfile(path, copy)
        with h5py.File(copy, "r+") as g:
            g["/h5md/modules/dem2d"].attrs["version"] = np.array(version, dtype=np.int32)
        r = export_frame(copy)
        v = f"{version[0]}.{version[1]}"
        mine = f"{SCHEMA_VERSION[0]}.{SCHEMA_VERSION[1]}"
        if accept and r.returncode != 0:
            report(f"reader rejects schema version {v} (same major): {r.stderr.strip()}")
        if not accept:
            if r.returncode == 0:
                report(f"reader accepts schema version {v} (another major)")
            elif v not in r.stderr or mine not in r.stderr:
                report(f"reader's rejection of schema version {v} does not name both {v} and {mine}: "
                       f"{r.stderr.strip()}")
        os.remove(copy)


# -------------------------------------------------------------------------------------- main
def run(cmd, cwd):
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", help="CMake build directory (holds tools/dem-sim and tools/dem-export)")
    ap.add_argument("--workdir", help="where to write the run files (default: a new temporary directory)")
    ap.add_argument("--spec", default=DEFAULT_SPEC, help="specification to check against")
    ap.add_argument("--file", nargs="+", help="check these run files instead of running dem-sim")
    args = ap.parse_args()

    spec, spec_problems = parse_spec(args.spec)
    for p in spec_problems:
        print(p)
    mismatches = len(spec_problems)

    build = os.path.abspath(args.build)
    sim = os.path.join(build, "tools", "dem-sim")
    export = os.path.join(build, "tools", "dem-export")
    targets = []  # (label, path, scene text or None, check reader)
    if args.file:
        temporary, work = False, None
        targets = [(os.path.basename(p), os.path.abspath(p), None, False) for p in args.file]
    else:
        for tool in (sim, export):
            if not os.access(tool, os.X_OK):
                sys.exit(f"FAILED: {tool} not found (build the project first)")
        temporary = not args.workdir
        work = os.path.abspath(args.workdir or tempfile.mkdtemp(prefix="dem-schema-"))
        os.makedirs(work, exist_ok=True)
        for name in ("tiny.scene", "prepared.h5", "start.data", "from-lammps.h5"):
            if os.path.exists(os.path.join(work, name)):
                os.remove(os.path.join(work, name))
        with open(os.path.join(work, "tiny.scene"), "w", encoding="utf-8") as f:
            f.write(SCENE)
        run([sim, "tiny.scene", "--steps", "200", "--sample-interval", "50", "--frame-interval", "100",
             "--out", "prepared.h5", "-q"], work)
        run([export, "prepared.h5", "--format", "lammps-data", "--out", "start.data"], work)
        run([sim, "--from-lammps", "start.data", "--shear-rate", "1e-2", "--steps", "120",
             "--sample-interval", "40", "--frame-interval", "0", "--out", "from-lammps.h5", "-q"], work)
        targets = [("prepared.h5", os.path.join(work, "prepared.h5"), SCENE, True),
                   ("from-lammps.h5", os.path.join(work, "from-lammps.h5"), "", True)]
        print(f"run files in {work}")

    for label, path, scene_text, reader in targets:
        report = Report(label)
        with h5py.File(path, "r") as f:
            found = check_schema(f, spec, report)
            check_conventions(f, report, scene_text)
        if reader:
            check_reader(export, path, os.path.dirname(path), report)
        print(f"{label}: {len(found)} objects and attributes, {len(report.problems)} mismatches")
        mismatches += len(report.problems)

    if temporary and not mismatches:
        shutil.rmtree(work)  # keep the files only when they show a mismatch
    print(f"schema check: {len(spec)} entries, {mismatches} mismatches")
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
