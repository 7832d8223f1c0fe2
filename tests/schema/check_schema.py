#!/usr/bin/env python3
"""Check dem-sim run files against the written schema, schemas/run-file.md.

Runs BUILD_DIR/tools/dem-sim on two tiny scenes (a prepared system read from a scene file, with a
checkpoint cadence and USER set, and a run started from a LAMMPS data file that dem-export wrote
from the first run, without USER), then walks each produced file with h5py and checks

  (a) every group, dataset and attribute in the file is listed in the spec,
  (b) every entry listed in the spec is in the file (respecting the Presence column),
  (c) kinds, HDF5 types and shapes match the spec (T, N, K, M and E resolved from the file; T, K,
      M and E dimensions must be extendible, all others fixed),
  (d) /h5md@version is [1, 1] and /h5md/modules/dem2d@version is [1, 3],
  (e) the conventions the spec states (ascending ids, z = 0, triclinic edges rows, wrapped
      Lees-Edwards offset, hard-linked step/time of the frame elements, identical step/time across
      observables, time = step * dt, frame and sample schedule, /parameters@N and @phi, author,
      ...), the checkpoints (steps, strain, box, state, contact records, frames/samples counts,
      parameters text) and the events (kinds of a fresh run, order, JSON details),
  (f) the reader (dem-export) reads the file, accepts another minor version and rejects another
      major version with a message naming both versions; dem-sim --verify reproduces every
      checkpoint segment; no <file>.partial is left behind.

Prints one line per mismatch, then 'schema check: N entries, M mismatches', and exits 1 if there
is any; the last line is the shared checklist's 'schema conformance: N passed, M failed' (one
check for the specification's tables, one per run file).

Usage: check_schema.py BUILD_DIR [--workdir DIR] [--spec SPEC.md] [--file RUN.h5 ...]
  --workdir  where the run files go (default: a temporary directory, removed unless a check fails)
  --spec  the specification to check against (default: schemas/run-file.md of this checkout)
  --file  check these existing run files instead of running dem-sim (skips (f), the scene-text
          and author checks; the fresh-run expectations apply only to files that were neither
          restarted nor stopped early)
Needs numpy and h5py: run it with the system Python (/usr/bin/python3).
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SPEC = os.path.normpath(os.path.join(HERE, "..", "..", "schemas", "run-file.md"))

H5MD_VERSION = [1, 1]
SCHEMA_VERSION = [1, 6]
LEES_EDWARDS_VERSION = [1, 0]

KINDS = {"group", "dataset", "attribute"}
TYPES = {"-", "int32", "int64", "float64", "string", "vlstring"}
PRESENCES = {"always", "prepared", "preparation-checkpointed"}
DIMS = "TNKME"  # symbolic dimensions; all but N are extendible
EXTENDIBLE = {"T", "K", "M", "E", "P", "Q", "R"}
SHAPE_RE = re.compile(r"^\((?:[0-9]+|[TNKMEPQR])(?:,(?:[0-9]+|[TNKMEPQR]))*\)$")
PATH_RE = re.compile(r"^`(/[^`]*)`$")
COLUMNS = ["path", "kind", "type", "shape", "units", "default", "since", "presence", "description"]

P = "/particles/all"
POSITION = P + "/position"
# Frame elements whose step and time are hard links to those of position (spec: /particles/all).
LINKED_ELEMENTS = ["velocity", "force", "omega", "torque", "pressure", "box/edges", "box/lees_edwards/offset",
                   "box/lees_edwards/shear_velocity"]
STATE_COLUMNS = ["x", "y", "vx", "vy", "omega", "fx", "fy", "torque"]
EVENT_KINDS = {"created", "prepared", "shear-started", "snapshot", "checkpoint", "restarted",
               "parameter-changed", "stopped", "preparation-checkpoint"}
# /parameters attributes that are run facts, not scene keys (not in the parameters text).
PARAMETER_FACTS = {"threads", "target-steps", "kernel", "prepared-relaxation-steps", "prepared-kinetic-energy"}
WALL_CLOCK_RE = re.compile(r"^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z$")
CHECK_USER = "schema-check-user"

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
        extra = []
        if tid.is_variable_str():
            if tid.get_cset() != h5py.h5t.CSET_UTF8:
                extra.append("ASCII")
            if tid.get_strpad() != h5py.h5t.STR_NULLTERM:
                extra.append("not NUL-terminated")
            return "vlstring" if not extra else "vlstring (" + ", ".join(extra) + ")"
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
    prepared = is_prepared_file(f)

    dims = {"N": length_of(f, "/particles/all/id"), "K": length_of(f, "/checkpoints/step"),
            "M": length_of(f, "/checkpoints/contact_ids"), "E": length_of(f, "/events/step"),
            "P": length_of(f, "/preparation/checkpoints/step"),
            "Q": length_of(f, "/preparation/checkpoints/contact_ids"), "R": length_of(f, "/pairs/ids")}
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
        required = (major == SCHEMA_VERSION[0] and minor <= file_minor) and (
            e["presence"] == "always" or (e["presence"] == "prepared" and prepared)
            or (e["presence"] == "preparation-checkpointed" and "preparation" in f))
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
            elif w in dims:
                n = dims[w]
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
                if w in EXTENDIBLE and not extendible:
                    report(f"{path}: dimension {k} ({w}) is not extendible (maxshape {maxshape})")
                if w not in EXTENDIBLE and maxshape[k] != got:
                    report(f"{path}: fixed dimension {k} has maxshape {maxshape[k]}, expected {got}")

    # (d) versions
    # A file declares the earliest minor that describes it: up to 1.4, 1.3 unless its preparation
    # was checkpointed (1.4's /preparation); from 1.5 every new file stores its frames' pairs.
    if "shear-start" in f["parameters"].attrs:
        declared = SCHEMA_VERSION
    elif "pairs" in f:
        declared = [SCHEMA_VERSION[0], 5]
    else:
        declared = [SCHEMA_VERSION[0], 4 if "preparation" in f else 3]
    for obj, want in (("/h5md", H5MD_VERSION), ("/h5md/modules/dem2d", declared)):
        v = read_attr(f, obj, "version")
        if v is None or list(np.asarray(v).ravel()) != want:
            report(f"{obj}@version is {None if v is None else list(np.asarray(v).ravel())}, expected {want}")
    return found


# ------------------------------------------------------------------------ convention checks
def getter(f):
    def get(path):
        try:
            obj = f[path]
            return obj[()] if isinstance(obj, h5py.Dataset) else None
        except KeyError:
            return None
    return get


def same_object(a, b):
    """True iff the h5py objects a and b are one HDF5 object (hard links to it)."""
    if a != b:  # h5py compares the file number and object address
        return False
    ia, ib = h5py.h5o.get_info(a.id), h5py.h5o.get_info(b.id)
    return ia.fileno == ib.fileno and getattr(ia, "addr", None) == getattr(ib, "addr", None)


def events_of(f):
    """[(step, time, wall_clock, kind, detail text)] of /events, or None if it cannot be read."""
    try:
        cols = [f["/events/" + n][()] for n in ("step", "time", "wall_clock", "kind", "detail")]
    except KeyError:
        return None
    if len({len(c) for c in cols}) != 1:
        return None
    dec = [[x.decode("utf-8") if isinstance(x, bytes) else str(x) for x in c] for c in cols[2:]]
    return [(int(cols[0][k]), float(cols[1][k]), dec[0][k], dec[1][k], dec[2][k]) for k in range(len(cols[0]))]


def is_prepared_file(f):
    """Presence 'prepared': empty /parameters@from-lammps and not a branch file."""
    if read_attr(f, "/parameters", "from-lammps", "") != "":
        return False
    ev = events_of(f)
    if ev and ev[0][3] == "created":
        try:
            return "branched_from" not in json.loads(ev[0][4])
        except (ValueError, TypeError):
            pass
    return True


def infer_fresh(f):
    """A file that was neither restarted nor stopped early: no 'restarted' event, last 'stopped' done."""
    ev = events_of(f)
    if not ev or any(e[3] == "restarted" for e in ev) or ev[-1][3] != "stopped":
        return False
    try:
        return json.loads(ev[-1][4]).get("reason") == "done"
    except (ValueError, AttributeError):
        return False


def window_frame_steps(f, target):
    """1.5's frame-strain frames of a fresh run at one rate: the first step with its strain in
    [window-start, window-end], and the first step at or past each multiple of frame-strain in it
    (strain = rate * (dt * step), as the box computes it)."""
    frame_strain = read_attr(f, "/parameters", "frame-strain", 0.0)
    if not frame_strain:
        return set()
    rate, dt = read_attr(f, "/parameters", "shear-rate"), read_attr(f, "/parameters", "dt")
    lo, hi = read_attr(f, "/parameters", "window-start"), read_attr(f, "/parameters", "window-end")
    steps = np.arange(0, target + 1, dtype=np.int64)
    strain = rate * (dt * steps.astype(np.float64))
    before = rate * (dt * (steps - 1).astype(np.float64))
    inside = (strain >= lo) & (strain <= hi)
    crossed = (before < lo) | (np.floor(strain / frame_strain) != np.floor(before / frame_strain))
    return {int(s) for s in steps[inside & crossed]}


def check_pairs(f, report, tolerance=1e-12):
    """1.5's /pairs: row ranges contiguous, ids ascending within a frame, and the pair forces sum
    to each frame's particle forces and torques (the Lees-Edwards minimum image for n_ij)."""
    if "pairs" not in f:
        return
    first, count = f["pairs/first"][()], f["pairs/count"][()]
    frames = len(f[POSITION + "/step"])
    if len(first) != frames or len(count) != frames:
        report(f"/pairs: {len(first)} first and {len(count)} count rows for {frames} frames")
        return
    if len(first) and (first[0] != 0 or np.any(first[1:] != first[:-1] + count[:-1])):
        report("/pairs/first: the frames' row ranges are not contiguous")
        return
    ids_all, normal_all, tangential_all = f["pairs/ids"][()], f["pairs/normal"][()], f["pairs/tangential"][()]
    index = {int(v): k for k, v in enumerate(f[P + "/id"][()])}
    radius = 0.5 * f[P + "/diameter"][()]
    for t in range(frames):
        rows = slice(int(first[t]), int(first[t] + count[t]))
        ids, normal, tangential = ids_all[rows], normal_all[rows], tangential_all[rows]
        if np.any(ids[:, 0] >= ids[:, 1]):
            report(f"/pairs/ids: frame {t} has a pair with id_i >= id_j")
        keys = ids[:, 0] * (len(index) + 2) + ids[:, 1]
        if len(keys) > 1 and not np.all(np.diff(keys) > 0):
            report(f"/pairs/ids: frame {t}'s pairs are not sorted ascending by (id_i, id_j)")
        edges = f[P + "/box/edges/value"][t]
        lx, ly, offset = edges[0, 0], edges[1, 1], edges[1, 0]
        x = f[POSITION + "/value"][t][:, :2]
        i = np.array([index[int(v)] for v in ids[:, 0]], dtype=np.int64)
        j = np.array([index[int(v)] for v in ids[:, 1]], dtype=np.int64)
        d = x[i] - x[j]
        up, down = d[:, 1] > 0.5 * ly, d[:, 1] < -0.5 * ly
        d[up, 1] -= ly
        d[up, 0] -= offset
        d[down, 1] += ly
        d[down, 0] += offset
        d[:, 0] -= lx * np.round(d[:, 0] / lx)
        n = d / np.hypot(d[:, 0], d[:, 1])[:, None]
        on_i = (normal[:, 0] + normal[:, 1])[:, None] * n + tangential
        force = np.zeros_like(x)
        np.add.at(force, i, on_i)
        np.add.at(force, j, -on_i)
        cross = n[:, 0] * tangential[:, 1] - n[:, 1] * tangential[:, 0]
        torque = np.zeros(len(x))
        np.add.at(torque, i, -radius[i] * cross)
        np.add.at(torque, j, -radius[j] * cross)
        stored_f = f[P + "/force/value"][t][:, :2]
        stored_t = f[P + "/torque/value"][t]
        scale_f = max(np.abs(stored_f).max(), 1e-300)
        scale_t = max(np.abs(stored_t).max(), 1e-300)
        if np.abs(force - stored_f).max() > tolerance * scale_f:
            report(f"/pairs: frame {t}'s pair forces sum to particle forces off by "
                   f"{np.abs(force - stored_f).max():.3g} (largest force {scale_f:.3g})")
        if np.abs(torque - stored_t).max() > tolerance * scale_t:
            report(f"/pairs: frame {t}'s tangential forces give torques off by "
                   f"{np.abs(torque - stored_t).max():.3g} (largest torque {scale_t:.3g})")


def check_conventions(f, spec, report, scene_text=None, author=None, fresh=None):
    """(e): the value-level conventions the spec states. Silently skips what (a)-(c) already
    reported as missing. `fresh`: the file is a fresh run that reached its target (None: infer)."""
    get = getter(f)
    if fresh is None:
        fresh = infer_fresh(f)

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
            if area == "particles" and el != ref:
                for d in ("step", "time"):
                    if d in f[el] and d in f[ref] and not same_object(f[el + "/" + d], f[ref + "/" + d]):
                        report(f"{el}/{d}: not a hard link to {ref}/{d}")
            for d, want in (("step", step_ref), ("time", time_ref)):
                got = get(el + "/" + d)
                if got is not None and want is not None and not np.array_equal(got, want):
                    report(f"{el}/{d}: differs from {ref}/{d}")
            value = get(el + "/value")
            if value is not None and len(value) != len(step_ref):
                report(f"{el}/value: {len(value)} rows, {ref}/step has {len(step_ref)}")

    linked = [P + "/" + e for e in LINKED_ELEMENTS]
    found_linked = sorted(set(elements(P)) - {POSITION})
    if found_linked and found_linked != sorted(linked):
        report(f"{P}: frame elements {found_linked}, expected {sorted(linked)}")
    for d in ("step", "time"):
        if POSITION + "/" + d in f:
            rc = h5py.h5o.get_info(f[POSITION + "/" + d].id).rc
            if rc != 1 + len(found_linked):
                report(f"{POSITION}/{d}: link count {rc}, expected {1 + len(found_linked)} (position + linked elements)")

    # frame and sample schedules (a fresh run that reached its target)
    if fresh and target is not None and frame_interval is not None and "particles" in schedules:
        want = {0, int(target)} | ({s for s in range(0, int(target) + 1, int(frame_interval))}
                                   if frame_interval > 0 else set())
        want |= window_frame_steps(f, int(target))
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
    if ids is not None and n is not None and n != len(ids):
        report(f"/parameters@N is {n} but /particles/all/id has {len(ids)} entries")
    phi = read_attr(f, "/parameters", "phi")
    diameter = get(P + "/diameter")
    if phi is not None and diameter is not None and edges is not None and len(edges):
        area = 0.0
        for d in diameter:  # as the writer resolves it: ascending id order, r = d / 2
            r = 0.5 * float(d)
            area += math.pi * r * r
        resolved = area / (float(edges[0, 0, 0]) * float(edges[0, 1, 1]))
        lammps = read_attr(f, "/parameters", "from-lammps", "") != ""
        tol = 1e-12 if lammps else 1e-9  # resolved from the data file / the box is sized for it
        if not math.isclose(phi, resolved, rel_tol=tol, abs_tol=0.0):
            report(f"/parameters@phi is {phi!r}, but sum(pi r^2) / box area is {resolved!r}")
    got_author = read_attr(f, "/h5md/author", "name")
    if author is not None and got_author is not None and got_author != author:
        report(f"/h5md/author@name is {got_author!r}, expected {author!r}")
    if scene_text is not None:
        scene = get("/parameters/scene")
        if scene is not None:
            scene = scene.decode("utf-8") if isinstance(scene, bytes) else str(scene)
            if scene != scene_text:
                report("/parameters/scene: differs from the scene file given to dem-sim")
    check_checkpoints(f, spec, report, fresh)
    check_events(f, report, fresh)


def parse_parameters_text(text):
    """[(key, value text)] of a /checkpoints/parameters row; raises ValueError when malformed."""
    out = []
    if text and not text.endswith("\n"):
        raise ValueError("does not end with a newline")
    for k, line in enumerate(text.split("\n")[:-1] if text else [], 1):
        if line.strip(" \t\r") == "":
            continue
        if "=" not in line:
            raise ValueError(f"line {k} has no '='")
        key_raw, value_raw = line.split("=", 1)
        key, value = key_raw.strip(" \t\r"), value_raw.strip(" \t\r")
        if not key or key_raw != key + " " or value_raw != " " + value:  # the writer's exact form
            raise ValueError(f"line {k} is not 'key = value': {line!r}")
        out.append((key, value))
    return out


def parameter_matches(value_text, attr):
    """The text value of the parameters text equals the /parameters attribute value."""
    if isinstance(attr, str):
        return value_text == attr
    if isinstance(attr, (np.integer, int)):
        try:
            return int(value_text) == int(attr)
        except ValueError:
            return False
    try:
        return float(value_text) == float(attr) or (math.isnan(float(value_text)) and math.isnan(float(attr)))
    except ValueError:
        return False


def wrap_offset(value, lx):
    w = math.fmod(value, lx)
    if w < 0.0:
        w += lx
    if w >= lx:
        w -= lx
    return w


def check_checkpoints(f, spec, report, fresh):
    """/checkpoints: the rules of the spec's /checkpoints section."""
    get = getter(f)
    C = "/checkpoints"
    names = ["step", "time", "strain", "box", "box_reference_step", "state", "contact_first", "contact_count",
             "contact_ids", "contact_springs", "frames", "samples", "parameters"]
    cp = {n: get(f"{C}/{n}") for n in names}
    if any(v is None for v in cp.values()):
        return  # (b) reported it
    step, K = cp["step"].astype(np.int64), len(cp["step"])
    if any(len(cp[n]) != K for n in names if n not in ("contact_ids", "contact_springs")):
        return  # (c) reported it
    if K == 0:
        report(f"{C}: no checkpoint (a committed file ends with one)")
        return
    dt = read_attr(f, "/parameters", "dt")
    rate = read_attr(f, "/parameters", "shear-rate")
    frame_steps = get(POSITION + "/step")
    sample_steps = get("/observables/strain/step")
    edges = get(P + "/box/edges/value")
    if np.any(np.diff(step) < 0):
        report(f"{C}/step: decreases: {step.tolist()[:12]}")
    if fresh:
        if np.any(np.diff(step) <= 0):
            report(f"{C}/step: not strictly increasing in a fresh run: {step.tolist()[:12]}")
        if step[0] != 0:
            report(f"{C}/step: starts at {step[0]}, expected 0")
        if frame_steps is not None and len(frame_steps) and step[-1] != frame_steps[-1]:
            report(f"{C}/step: ends at {step[-1]}, the last frame is at step {frame_steps[-1]}")
    if dt is not None and not np.array_equal(cp["time"], step.astype(np.float64) * dt):
        report(f"{C}/time: differs from step * dt")

    # box and reference point
    box, ref_step = cp["box"], cp["box_reference_step"].astype(np.int64)
    if box.ndim == 2 and box.shape[1] == 8:
        lx, ly, xlo, ylo, b_rate, b_dt, ref_off, ref_strain = (box[:, c] for c in range(8))
        if edges is not None and edges.ndim == 3 and len(edges):
            if np.any(lx != edges[0, 0, 0]) or np.any(ly != edges[0, 1, 1]):
                report(f"{C}/box: lx, ly differ from the box edges")
        for col, attr in ((xlo, "origin_x"), (ylo, "origin_y")):
            want = read_attr(f, P + "/box", attr)
            if want is not None and np.any(col != want):
                report(f"{C}/box: {attr[-1]}lo differs from {P}/box@{attr}")
        if dt is not None and np.any(b_dt != dt):
            report(f"{C}/box: dt differs from /parameters@dt")
        if fresh and rate is not None and np.any(b_rate != rate):
            report(f"{C}/box: shear_rate differs from /parameters@shear-rate")
        if np.any(ref_off < 0.0) or np.any(ref_off >= lx):
            report(f"{C}/box: reference_offset not wrapped into [0, Lx)")
        if np.any(ref_step < 0) or np.any(ref_step > step):
            report(f"{C}/box_reference_step: not within [0, step]")
        for k in range(K):
            e = float(b_dt[k]) * float(step[k] - ref_step[k])
            strain = float(ref_strain[k]) + float(b_rate[k]) * e
            if cp["strain"][k] != strain:
                report(f"{C}/strain[{k}]: {cp['strain'][k]!r}, reference point gives {strain!r}")
                break
        # frames and samples of the same step
        offset = get(P + "/box/lees_edwards/offset/value")
        strain_obs = get("/observables/strain/value")
        frames, samples = cp["frames"].astype(np.int64), cp["samples"].astype(np.int64)
        state = cp["state"]
        frame_values = {n: get(f"{P}/{n}/value") for n in ("position", "velocity", "omega", "force", "torque")}
        for k in range(K):
            fr = int(frames[k]) - 1
            if frame_steps is not None and 0 <= fr < len(frame_steps) and frame_steps[fr] == step[k]:
                if offset is not None and fr < len(offset):
                    e = float(b_dt[k]) * float(step[k] - ref_step[k])
                    want = wrap_offset(float(ref_off[k]) + (float(b_rate[k]) * float(ly[k])) * e, float(lx[k]))
                    if offset[fr] != want:
                        report(f"{C}: checkpoint {k} box gives offset {want!r}, frame {fr} has {offset[fr]!r}")
                if any(v is None for v in frame_values.values()) or state.ndim != 3:
                    continue
                pos, vel, om, frc, tq = (frame_values[n] for n in ("position", "velocity", "omega", "force", "torque"))
                want = [pos[fr, :, 0], pos[fr, :, 1], vel[fr, :, 0], vel[fr, :, 1], om[fr], frc[fr, :, 0],
                        frc[fr, :, 1], tq[fr]]
                # a second checkpoint at one step (restart with changed physics) has the new law's forces
                columns = 5 if k > 0 and step[k - 1] == step[k] else 8
                for c, (name, w) in list(enumerate(zip(STATE_COLUMNS, want)))[:columns]:
                    if not np.array_equal(state[k, :, c], w):
                        report(f"{C}/state[{k}]: column {name} differs from frame {fr} of the same step")
            sm = int(samples[k]) - 1
            if sample_steps is not None and strain_obs is not None and 0 <= sm < len(sample_steps) \
                    and sample_steps[sm] == step[k] and strain_obs[sm] != cp["strain"][k]:
                report(f"{C}/strain[{k}]: differs from /observables/strain/value[{sm}] of the same step")

    # frames / samples counts
    for name, steps_of in (("frames", frame_steps), ("samples", sample_steps)):
        counts = cp[name].astype(np.int64)
        if np.any(np.diff(counts) < 0):
            report(f"{C}/{name}: decreases")
        if steps_of is None:
            continue
        if counts[-1] != len(steps_of):
            report(f"{C}/{name}: last checkpoint has {counts[-1]}, the file has {len(steps_of)} rows")
        want = np.searchsorted(steps_of, step, side="right")
        if not np.array_equal(counts, want):
            report(f"{C}/{name}: {counts.tolist()[:12]}, rows with step <= checkpoint step: {want.tolist()[:12]}")

    # contact records
    first, count = cp["contact_first"].astype(np.int64), cp["contact_count"].astype(np.int64)
    pair_ids, springs = cp["contact_ids"], cp["contact_springs"]
    M = len(pair_ids)
    if np.any(count < 0) or first[0] != 0 or np.any(first[1:] != first[:-1] + count[:-1]) \
            or first[-1] + count[-1] != M:
        report(f"{C}/contact_first, contact_count: records not contiguous in checkpoint order "
               f"(first {first.tolist()[:8]}, count {count.tolist()[:8]}, M = {M})")
    else:
        ids = get(P + "/id")
        idset = set(int(i) for i in ids) if ids is not None else None
        kernel = read_attr(f, "/parameters", "kernel", "")
        if "friction" not in kernel and M:
            report(f"{C}/contact_ids: {M} records for kernel {kernel!r} without friction")
        for k in range(K):
            a, b = int(first[k]), int(first[k] + count[k])
            pi, sp = pair_ids[a:b], springs[a:b]
            if not len(pi):
                continue
            if np.any(pi[:, 0] >= pi[:, 1]):
                report(f"{C}/contact_ids: checkpoint {k} has a record with id_i >= id_j")
            if idset is not None and not set(int(i) for i in pi.ravel()) <= idset:
                report(f"{C}/contact_ids: checkpoint {k} names ids not in {P}/id")
            keys = [(int(x), int(y)) for x, y in pi]
            if any(keys[q] >= keys[q + 1] for q in range(len(keys) - 1)):
                report(f"{C}/contact_ids: checkpoint {k} records not strictly ascending by (id_i, id_j)")
            if not np.all(np.isfinite(sp)) or np.any((sp[:, 0] == 0.0) & (sp[:, 1] == 0.0)):
                report(f"{C}/contact_springs: checkpoint {k} has a non-finite or zero spring")

    # parameters text
    attrs = {}
    if "/parameters" in f:
        for name in f["/parameters"].attrs:
            if name not in PARAMETER_FACTS:
                attrs[name] = read_attr(f, "/parameters", name)
    spec_order = [p.split("@", 1)[1] for p in spec if p.startswith("/parameters@") and p.split("@", 1)[1] in attrs]
    texts = [t.decode("utf-8") if isinstance(t, bytes) else str(t) for t in cp["parameters"]]
    # Keys a restart changed before the run began (1.4: a continued preparation), named by their
    # parameter-changed events before the first checkpoint event.
    changed_before_run = set()
    for step, time, wall, kind, text in (events_of(f) or []):
        if kind == "checkpoint":
            break
        if kind == "parameter-changed":
            try:
                changed_before_run.add(json.loads(text).get("key"))
            except ValueError:
                pass
    for k, text in enumerate(texts):
        try:
            items = parse_parameters_text(text)
        except ValueError as e:
            report(f"{C}/parameters[{k}]: {e}")
            continue
        keys = [key for key, _ in items]
        if keys != spec_order:
            report(f"{C}/parameters[{k}]: keys {keys}, expected the /parameters scene keys in spec order {spec_order}")
        if k == 0 or fresh:
            for key, value in items:
                if k == 0 and key in changed_before_run:
                    continue  # a continued preparation's restart changed it (an event says so)
                if key in attrs and not parameter_matches(value, attrs[key]):
                    report(f"{C}/parameters[{k}]: {key} = {value}, /parameters@{key} is {attrs[key]!r}")
    if fresh and len(set(texts)) > 1:
        report(f"{C}/parameters: rows differ within a fresh run")


def check_events(f, report, fresh):
    """/events: kinds, details, and their references to frames and checkpoints."""
    ev = events_of(f)
    if ev is None:
        return  # (b)/(c) reported it
    E = "/events"
    dt = read_attr(f, "/parameters", "dt")
    details = []
    required = {"created": {"parameters": str, "version": str, "build_type": str, "host": str},
                "prepared": {"relaxation_steps": int, "kinetic_energy_per_particle": (int, float)},
                "shear-started": {"shear_rate": (int, float)},  # and from 1.6 "start" (below)
                "snapshot": {"frame": int},
                "checkpoint": {"checkpoint": int, "contacts": int},
                "restarted": {"checkpoint": int, "step": int, "version": str, "build_type": str, "host": str},
                "parameter-changed": {"key": str, "from": (int, float, str), "to": (int, float, str),
                                      "affects_trajectory": bool},
                "stopped": {"reason": str},
                "preparation-checkpoint": {"checkpoint": int, "relaxation_step": int, "contacts": int}}
    for k, (step, time, wall, kind, text) in enumerate(ev):
        if not WALL_CLOCK_RE.match(wall):
            report(f"{E}/wall_clock[{k}]: {wall!r} is not YYYY-MM-DDTHH:MM:SSZ")
        if dt is not None and time != float(step) * dt:
            report(f"{E}/time[{k}]: {time!r} differs from step * dt")
        try:
            d = json.loads(text)
        except ValueError as e:
            report(f"{E}/detail[{k}] ({kind}): not JSON: {e}")
            d = None
        if d is not None and not isinstance(d, dict):
            report(f"{E}/detail[{k}] ({kind}): not a JSON object")
            d = None
        details.append(d)
        if kind not in EVENT_KINDS:
            report(f"{E}/kind[{k}]: unknown kind {kind!r}")
            continue
        if d is None:
            continue
        want = dict(required[kind])
        if kind == "created":
            want.update({"branched_from": str, "checkpoint": int} if "branched_from" in d else {"scene": str})
        if kind == "stopped":
            want.update({"signal": int} if d.get("reason") == "signal" else
                        {"message": str} if d.get("reason") == "error" else {})
            if d.get("reason") not in ("done", "signal", "error"):
                report(f"{E}/detail[{k}] (stopped): reason {d.get('reason')!r}")
        for field, typ in want.items():
            v = d.get(field)
            if field not in d or isinstance(v, bool) != (typ is bool) or not isinstance(v, typ):
                report(f"{E}/detail[{k}] ({kind}): field {field!r} missing or not {typ}: {text[:120]}")
    kinds = [e[3] for e in ev]
    steps = [e[0] for e in ev]

    # snapshots and checkpoints refer to the rows they were written with
    frame_steps = read_or_none(f, POSITION + "/step")
    cp_steps = read_or_none(f, "/checkpoints/step")
    cp_count = read_or_none(f, "/checkpoints/contact_count")
    prep_steps = read_or_none(f, "/preparation/checkpoints/step")
    prep_events = [(details[k] or {}) for k in range(len(ev)) if kinds[k] == "preparation-checkpoint"]
    if prep_steps is not None or prep_events:
        rows = [] if prep_steps is None else [int(x) for x in prep_steps]
        if [d.get("checkpoint") for d in prep_events] != list(range(len(rows))) or \
                [d.get("relaxation_step") for d in prep_events] != rows:
            report(f"{E}: 'preparation-checkpoint' events {prep_events[:5]} do not name the rows of "
                   f"/preparation/checkpoints (relaxation steps {rows[:5]})")
    for kind, field, rows in (("snapshot", "frame", frame_steps), ("checkpoint", "checkpoint", cp_steps)):
        got = [(details[k] or {}).get(field) for k in range(len(ev)) if kinds[k] == kind]
        got_steps = [steps[k] for k in range(len(ev)) if kinds[k] == kind]
        if rows is None:
            continue
        if got != list(range(len(rows))):
            report(f"{E}: '{kind}' events name {field}s {got[:10]}, expected 0..{len(rows) - 1}")
        elif got_steps != [int(s) for s in rows]:
            report(f"{E}: '{kind}' events at steps {got_steps[:10]}, the {field}s are at {[int(s) for s in rows][:10]}")
    if cp_count is not None:
        got = [(details[k] or {}).get("contacts") for k in range(len(ev)) if kinds[k] == "checkpoint"]
        if len(got) == len(cp_count) and got != [int(c) for c in cp_count]:
            report(f"{E}: 'checkpoint' events' contacts {got[:10]} differ from /checkpoints/contact_count")

    if not ev:
        report(f"{E}: empty (every file starts with 'created')")
        return
    if kinds[0] != "created" or kinds.count("created") != 1:
        report(f"{E}: the first and only 'created' event must come first: {kinds[:6]}")
    prepared_file = is_prepared_file(f)
    if kinds.count("prepared") != (1 if prepared_file else 0):
        report(f"{E}: {kinds.count('prepared')} 'prepared' events, expected {1 if prepared_file else 0}")
    if not fresh:
        return
    # a fresh run that reached its target
    want_kinds = {"created", "shear-started", "snapshot", "checkpoint", "stopped"} | ({"prepared"} if prepared_file else set())
    if set(kinds) != want_kinds:
        report(f"{E}: kinds {sorted(set(kinds))}, a fresh run has {sorted(want_kinds)}")
    head = ["created"] + (["prepared"] if prepared_file else []) + ["snapshot", "shear-started", "checkpoint"]
    if kinds[:len(head)] != head:
        report(f"{E}: a fresh run starts with {head}, this one with {kinds[:len(head)]}")
    if kinds[-1] != "stopped" or kinds.count("stopped") != 1 or (details[-1] or {}).get("reason") != "done":
        report(f"{E}: a fresh run ends with one 'stopped' event with reason 'done': {ev[-1][3]} {ev[-1][4][:60]}")
    if any(b < a for a, b in zip(steps, steps[1:])):
        report(f"{E}/step: decreases within a fresh run")
    if any(s != 0 for s, kd in zip(steps, kinds) if kd in ("created", "prepared", "shear-started")):
        report(f"{E}: 'created', 'prepared' and 'shear-started' of a fresh run must be at step 0")
    d0 = details[0] or {}
    scene = read_or_none(f, "/parameters/scene")
    if scene is not None:
        scene = scene.decode("utf-8") if isinstance(scene, bytes) else str(scene)
        if d0.get("scene") != "/parameters/scene":
            report(f"{E}/detail[0] (created): scene must name /parameters/scene")
    texts = read_or_none(f, "/checkpoints/parameters")
    if texts is not None and len(texts):
        t0 = texts[0].decode("utf-8") if isinstance(texts[0], bytes) else str(texts[0])
        if d0.get("parameters") != t0:
            report(f"{E}/detail[0] (created): parameters differ from /checkpoints/parameters[0]")
    for field, obj, attr in (("version", "/h5md/creator", "version"), ("build_type", "/h5md/modules/dem2d", "build_type")):
        if d0.get(field) != read_attr(f, obj, attr):
            report(f"{E}/detail[0] (created): {field} {d0.get(field)!r} differs from {obj}@{attr}")
    for k, kd in enumerate(kinds):
        d = details[k] or {}
        if kd == "prepared":
            for field, attr in (("relaxation_steps", "prepared-relaxation-steps"),
                                ("kinetic_energy_per_particle", "prepared-kinetic-energy")):
                if field in d and read_attr(f, "/parameters", attr) is not None and d[field] != read_attr(f, "/parameters", attr):
                    report(f"{E}/detail[{k}] (prepared): {field} {d[field]!r} differs from /parameters@{attr}")
        if kd == "shear-started" and "shear-start" in f["parameters"].attrs and "start" not in d:
            report(f"{E}/detail[{k}] (shear-started): no start field in a 1.6 file")
        if kd == "shear-started" and "start" in d and d["start"] != read_attr(f, "/parameters", "shear-start"):
            report(f"{E}/detail[{k}] (shear-started): start differs from /parameters@shear-start")
        if kd == "shear-started" and "shear_rate" in d and d["shear_rate"] != read_attr(f, "/parameters", "shear-rate"):
            report(f"{E}/detail[{k}] (shear-started): shear_rate differs from /parameters@shear-rate")


def read_or_none(f, path):
    try:
        obj = f[path]
    except KeyError:
        return None
    return obj[()] if isinstance(obj, h5py.Dataset) else None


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


def check_verify(sim, path, report):
    """(f): dem-sim --verify replays every checkpoint segment bit for bit (see Restart semantics)."""
    r = subprocess.run([sim, "--verify", path], capture_output=True, text=True)
    if r.returncode != 0:
        report(f"dem-sim --verify: exit {r.returncode}: {(r.stdout + r.stderr).strip()[-300:]}")


# -------------------------------------------------------------------------------------- main
def run(check, cmd, cwd, user=None):
    """Runs cmd in cwd with USER set to `user` (None: USER removed from the environment); the test
    ends (a failed check) when it fails."""
    env = {k: v for k, v in os.environ.items() if k != "USER"}
    if user is not None:
        env["USER"] = user
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env)
    check.require(r.returncode == 0, f"{os.path.basename(cmd[0])} {' '.join(cmd[1:])}",
                  f"{r.stdout[-2000:]}\n{r.stderr[-2000:]}")


def options(ap):
    # Absolute before setup() changes into the working directory.
    ap.add_argument("--spec", default=DEFAULT_SPEC, type=os.path.abspath, help="specification to check against")
    ap.add_argument("--file", nargs="+", type=os.path.abspath,
                    help="check these run files instead of running dem-sim")


def main():
    t = setup(__doc__, "schema conformance", options)
    args, sim, export, check = t.args, t.sim, t.export, t.check

    spec, spec_problems = parse_spec(args.spec)
    for p in spec_problems:
        print(p)
    check(not spec_problems, f"{args.spec}: {len(spec)} entries, {len(spec_problems)} problems in its tables")
    mismatches = len(spec_problems)

    targets = []  # (label, path, scene text or None, expected author or None, fresh or None, check reader)
    if args.file:
        targets = [(os.path.basename(p), p, None, None, None, False) for p in args.file]
    else:
        for tool in (sim, export):
            check.require(os.access(tool, os.X_OK), f"{tool} is built")
        work = t.work
        with open(os.path.join(work, "tiny.scene"), "w", encoding="utf-8") as f:
            f.write(SCENE)
        # checkpoints at 0, 75 (neither frame nor sample), 150 (sample), 200 (frame)
        # frame-strain frames at 40, 80 and 120 (strain 0.001, 0.002, 0.003) besides the interval's
        run(check, [sim, "tiny.scene", "--steps", "200", "--sample-interval", "50", "--frame-interval", "100",
             "--window-start", "0", "--window-end", "0.003", "--frame-strain", "0.001",
             "--checkpoint-interval", "75", "--out", "prepared.h5", "-q"], work, user=CHECK_USER)
        run(check, [export, "prepared.h5", "--format", "lammps-data", "--out", "start.data"], work)
        run(check, [sim, "--from-lammps", "start.data", "--shear-rate", "1e-2", "--steps", "120",
             "--sample-interval", "40", "--frame-interval", "0", "--out", "from-lammps.h5", "-q"], work, user=None)
        # The frozen 1.4 sample: a preparation stopped by SIGTERM, its relaxation checkpoint in
        # /preparation, then finished by --restart (tests/data/make-frozen-sample.sh).
        data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
        # The frozen 1.5 sample: frames by interval and by frame-strain, with their pairs.
        targets = [("prepared.h5", os.path.join(work, "prepared.h5"), SCENE, CHECK_USER, True, True),
                   ("from-lammps.h5", os.path.join(work, "from-lammps.h5"), "", "unknown", True, True),
                   ("run-schema-1.4.h5 (preparation checkpointed)", os.path.join(data, "run-schema-1.4.h5"),
                    None, None, False, False),
                   ("run-schema-1.5.h5 (frames with pairs)", os.path.join(data, "run-schema-1.5.h5"),
                    None, None, True, False),
                   ("run-schema-1.6.h5 (affine start)", os.path.join(data, "run-schema-1.6.h5"),
                    None, None, True, False)]
        print(f"run files in {work}")

    for label, path, scene_text, author, fresh, reader in targets:
        report = Report(label)
        with h5py.File(path, "r") as f:
            found = check_schema(f, spec, report)
            check_conventions(f, spec, report, scene_text, author, fresh)
            check_pairs(f, report)
        if reader:
            if os.path.exists(path + ".partial"):
                report(f"{path}.partial: left behind by a finished dem-sim")
            check_reader(export, path, os.path.dirname(path), report)
            check_verify(sim, path, report)
        check(not report.problems,
              f"{label}: {len(found)} objects and attributes, {len(report.problems)} mismatches")
        mismatches += len(report.problems)

    print(f"schema check: {len(spec)} entries, {mismatches} mismatches")
    return t.finish()  # a temporary working directory is kept only when it shows a mismatch


if __name__ == "__main__":
    sys.exit(main())
