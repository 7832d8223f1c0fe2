#!/usr/bin/env python3
"""dem-render as a user drives it, its pictures read back and checked against the run file.

* A small sheared cohesive run renders to PNG, SVG and PDF (each a valid file of its format, of
  the same page size); the PNG's size and the cell's place on it are the documented layout
  (margin 10, title band 24, colour-bar band 150, the cell's larger side --size).
* At every particle's centre the PNG has the colour its value maps to: p_i/p_rms and
  tau_i/tau_rms on RdBu_r over [-3, 3], omega_i/(-rate/2) on RdBu_r over [-10, 10] (and --range),
  |omega_i|/(rate/2) on viridis over [0, 10], the species' two flat colours: the colours computed
  here with matplotlib's own colour maps, the rms with numpy from the frames (h5py).
* Images: a disk crossing the top edge also appears at the bottom at (x - offset, y - ly)
  wrapped in x, one crossing the right edge at the left; checked at a point of each image inside
  the cell, for every such disk of the frame.
* --contacts: on each strong contact (F_n >= <F_n>) the line is black near both ends, also across
  an edge (drawn on both sides, through the Lees-Edwards minimum image); a 1.4 file is refused
  with its name and version.
* --panel: rows pressure, torque, spin, one column per run, each panel's colours by its own run's
  rms; --frames A:B: one PNG per frame named through %0Nd, on one scale (the largest p_rms).
* Output: a repeated command leaves an identical file (up to date, exit 0); another picture to
  the same name is refused (exit 1) and the file is left as it was.
* Bad input: an unknown field lists the valid ones, an unknown extension, a --frames name
  without %d (exit 2); a frame that does not exist says how many there are (exit 1).

Usage: check_render.py BUILD_DIR [--workdir DIR]
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import matplotlib
import matplotlib.image
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import digest, run, setup  # noqa: E402

MARGIN, TITLE, BAR = 10, 24, 150  # the documented layout (README)
RDBU = matplotlib.colormaps["RdBu_r"].resampled(8192)  # linear between the nodes, finely tabulated
VIRIDIS = matplotlib.colormaps["viridis"]
SPECIES = {1: (0x6b, 0xae, 0xd6), 2: (0xfd, 0x8d, 0x3c)}
TOLERANCE = 3.0  # in 8-bit levels: cairo's rounding, and viridis's table lookup in matplotlib


def frame_data(path, k):
    """Frame k as numpy arrays in id order, with its box and pairs (if any)."""
    with h5py.File(path, "r") as f:
        a = f["particles/all"]
        d = {"id": a["id"][()], "species": a["species"][()], "r": a["diameter"][()] / 2,
             "pos": a["position/value"][k][:, :2], "p": a["pressure/value"][k], "tau": a["torque/value"][k],
             "omega": a["omega/value"][k], "offset": a["box/lees_edwards/offset/value"][k],
             "sv": a["box/lees_edwards/shear_velocity/value"][k], "edges": a["box/edges/value"][k],
             "xlo": a["box"].attrs["origin_x"], "ylo": a["box"].attrs["origin_y"],
             "frames": a["position/value"].shape[0]}
        d["lx"], d["ly"] = d["edges"][0, 0], d["edges"][1, 1]
        if "pairs" in f:
            first, n = f["pairs/first"][k], f["pairs/count"][k]
            d["pair_ids"] = f["pairs/ids"][first:first + n]
            d["pair_normal"] = f["pairs/normal"][first:first + n]
    return d


def expected(field, d, vrange=None, p_rms=None):
    """Each particle's colour (0-255) as the README defines it, from matplotlib's maps (pressure
    by `p_rms` when given, else by the frame's own)."""
    rate = d["sv"] / d["ly"]
    if field == "species":
        return np.array([SPECIES[s] for s in d["species"]], float)
    if field == "pressure":
        v, lo, hi = d["p"] / (p_rms or np.sqrt(np.mean(d["p"] ** 2))), -(vrange or 3), vrange or 3
    elif field == "torque":
        v, lo, hi = d["tau"] / np.sqrt(np.mean(d["tau"] ** 2)), -(vrange or 3), vrange or 3
    elif field == "spin":
        v, lo, hi = d["omega"] / (-rate / 2), -(vrange or 10), vrange or 10
    else:
        v, lo, hi = np.abs(d["omega"]) / (abs(rate) / 2), 0, vrange or 10
    t = np.clip((v - lo) / (hi - lo), 0, 1)
    cmap = VIRIDIS if field == "spin-magnitude" else RDBU
    return np.asarray(cmap(t))[:, :3] * 255


def pixel(img, cell, d, x, y):
    """The 0-255 colour of the PNG at world (x, y) of the panel `cell` (--info's)."""
    px = cell["left"] + (x - d["xlo"]) * cell["scale"]
    py = cell["top"] + (d["ylo"] + d["ly"] - y) * cell["scale"]
    return img[int(np.floor(py)), int(np.floor(px))][:3] * 255


def read_png(path):
    img = matplotlib.image.imread(path)
    return img if img.dtype != np.uint8 else img / 255.0


def centres_match(img, cell, d, colours):
    """Largest colour difference over the particles' centres, and the worst particle."""
    diffs = [np.max(np.abs(pixel(img, cell, d, x, y) - c)) for (x, y), c in zip(d["pos"], colours)]
    return max(diffs), int(np.argmax(diffs))


def render(tool, args):
    r = run([tool] + args + ["--info"])
    info = json.loads(r.stdout) if r.returncode == 0 else None
    return r, info


def main():
    t = setup(__doc__, "dem-render")
    sim, check = t.sim, t.check
    tool = os.path.join(t.build, "tools", "dem-render")
    # 8000 steps at rate 1e-2: strain 0.2, so the last frame's offset (~1.9 d0) exceeds a disk's
    # diameter and an image at the wrong shift cannot pass for the right one.
    base = ["-q", "--N", "64", "--phi", "0.8", "--shear-rate", "1e-2", "--steps", "8000", "--frame-interval",
            "2000", "--relax-ke", "1e-6", "--threads", "1"]
    r = run([sim] + base + ["--attraction", "1e-3", "--out", "r.h5"])
    check.require(r.returncode == 0, "a small sheared cohesive run with frames", r.stderr)
    r = run([sim] + base + ["--attraction", "0", "--out", "dry.h5"])
    check.require(r.returncode == 0, "... and a dry one", r.stderr)
    d = frame_data("r.h5", 4)
    check.require(d["frames"] == 5, f"5 frames ({d['frames']})")

    # Formats and layout.
    r, info = render(tool, ["r.h5", "--out", "p.png"])
    check.require(r.returncode == 0, "dem-render r.h5 --out p.png", r.stderr)
    img = read_png("p.png")
    cell = info[0]["panels"][0]["cell"]
    scale = 800 / max(d["lx"], d["ly"])
    want_w = int(np.ceil(MARGIN + d["lx"] * scale + BAR + MARGIN))
    want_h = int(np.ceil(MARGIN + TITLE + d["ly"] * scale + MARGIN))
    check(img.shape[1] == want_w == info[0]["width"] and img.shape[0] == want_h == info[0]["height"],
          f"the PNG is {img.shape[1]} x {img.shape[0]}: the documented layout ({want_w} x {want_h})")
    check(cell["left"] == MARGIN and cell["top"] == MARGIN + TITLE and abs(cell["scale"] - scale) < 1e-9
          and info[0]["panels"][0]["frame"] == 4 and abs(info[0]["panels"][0]["box"]["offset"] - d["offset"]) < 1e-12,
          f"the cell at ({cell['left']}, {cell['top']}), {cell['scale']:.3f} px per d0, the last frame's box")
    for ext in ("svg", "pdf"):
        r = run([tool, "r.h5", "--out", f"p.{ext}"])
        check(r.returncode == 0 and os.path.getsize(f"p.{ext}") > 1000, f"... and p.{ext}")
    svg = ET.parse("p.svg").getroot()
    check(svg.get("width") == f"{want_w}pt" and svg.get("height") == f"{want_h}pt",
          f"the SVG is an XML document of the same page ({svg.get('width')} x {svg.get('height')})")
    pdf = open("p.pdf", "rb").read()
    check(pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
          and f"/MediaBox [ 0 0 {want_w} {want_h} ]".encode() in pdf and b"/CreationDate" not in pdf,
          "the PDF is a PDF of the same page, without a creation date (the same command, the same bytes)")
    check(open("p.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n", "the PNG has the PNG signature")

    # Colours at the particles' centres.
    for field, extra in (("pressure", []), ("torque", []), ("spin", []), ("spin-magnitude", []),
                         ("species", []), ("pressure", ["--range", "1.5"]), ("spin", ["--spin-range", "4"])):
        out = f"{field}{'-'.join([''] + extra)}.png"
        r, info = render(tool, ["r.h5", "--field", field, "--out", out] + extra)
        if not check(r.returncode == 0, f"--field {' '.join([field] + extra)}"):
            print(r.stderr)
            continue
        colours = expected(field, d, float(extra[1]) if extra else None)
        worst, i = centres_match(read_png(out), info[0]["panels"][0]["cell"], d, colours)
        check(worst <= TOLERANCE, f"{' '.join([field] + extra)}: every centre has its value's colour "
              f"(largest difference {worst:.1f} levels, particle {i})")

    # Images across the edges (pressure: a colour of its own for nearly every disk).
    colours = expected("pressure", d)
    xlo, ylo, lx, ly, off, s = d["xlo"], d["ylo"], d["lx"], d["ly"], d["offset"], cell["scale"]
    top, right = [], []
    for (x, y), rad, c in zip(d["pos"], d["r"], colours):
        depth = y + rad - (ylo + ly)  # how far it reaches into the cell above
        if depth * s >= 10:
            xi = xlo + (x - off - xlo) % lx  # the image below: (x - offset, y - ly), wrapped
            top.append(np.max(np.abs(pixel(img, cell, d, xi, ylo + depth / 2) - c)))
        depth = x + rad - (xlo + lx)
        if depth * s >= 10:
            right.append(np.max(np.abs(pixel(img, cell, d, xlo + depth / 2, y) - c)))
    check(len(top) > 0 and max(top) <= TOLERANCE,
          f"each of the {len(top)} disks crossing the top edge appears at the bottom at x - offset "
          f"(offset {off:.3f}; largest difference {max(top, default=0):.1f} levels)")
    check(len(right) > 0 and max(right) <= TOLERANCE,
          f"each of the {len(right)} disks crossing the right edge appears at the left")

    check_contacts(check, tool, d)
    check_panel_and_frames(check, tool)

    # Output files are never silently replaced.
    before = digest("p.png")
    r = run([tool, "r.h5", "--out", "p.png"])
    check(r.returncode == 0 and "up to date" in r.stderr and digest("p.png") == before,
          "the same command again: the identical file is left as it is (up to date)")
    r = run([tool, "r.h5", "--field", "torque", "--out", "p.png"])
    check(r.returncode == 1 and "refusing to overwrite" in r.stderr and digest("p.png") == before
          and not os.path.exists("p.png.partial"),
          f"another picture to the same name is refused, the file unchanged: {r.stderr.strip()}")

    # Bad input.
    r = run([tool, "r.h5", "--field", "velocity", "--out", "v.png"])
    check(r.returncode == 2 and "pressure, torque, spin, spin-magnitude, species" in r.stderr
          and r.stderr.count("\n") == 1, f"an unknown field lists the valid ones: {r.stderr.strip()}")
    r = run([tool, "r.h5", "--out", "p.jpg"])
    check(r.returncode == 2 and ".png, .svg or .pdf" in r.stderr and r.stderr.count("\n") == 1
          and not os.path.exists("p.jpg"), f"an unknown extension: {r.stderr.strip()}")
    r = run([tool, "r.h5", "--frame", "9", "--out", "f9.png"])
    check(r.returncode == 1 and "no frame 9" in r.stderr and "5 frames" in r.stderr and not os.path.exists("f9.png"),
          f"a frame that does not exist: {r.stderr.strip()}")
    r = run([tool, "r.h5", "--frames", "0:2", "--out", "movie.png"])
    check(r.returncode == 2 and "%d" in r.stderr, f"--frames without %d in the name: {r.stderr.strip()}")
    return t.finish()


def le_separation(d, i, j):
    """r_i - image(r_j), the minimum image as LeesEdwardsBox::separation takes it."""
    lx, ly = d["lx"], d["ly"]
    shift = d["offset"] - lx if d["offset"] >= lx / 2 else d["offset"]
    dx, dy = d["pos"][i] - d["pos"][j]
    if dy > ly / 2:
        dy, dx = dy - ly, dx - shift
    elif dy < -ly / 2:
        dy, dx = dy + ly, dx + shift
    if dx > lx / 2:
        dx -= lx
    elif dx < -lx / 2:
        dx += lx
    return np.array([dx, dy])


def wrap(d, p):
    """A point back into the cell by the Lees-Edwards rule (y first, with the offset, then x)."""
    x, y = p
    if y >= d["ylo"] + d["ly"]:
        x, y = x - d["offset"], y - d["ly"]
    elif y < d["ylo"]:
        x, y = x + d["offset"], y + d["ly"]
    return d["xlo"] + (x - d["xlo"]) % d["lx"], y


def check_contacts(check, tool, d):
    r, info = render(tool, ["r.h5", "--contacts", "--out", "c.png"])
    check.require(r.returncode == 0, "--contacts renders", r.stderr)
    img, cell = read_png("c.png"), info[0]["panels"][0]["cell"]
    index = {int(k): n for n, k in enumerate(d["id"])}
    normal = d["pair_normal"]
    contact = normal[:, 0] > 0
    fn = normal[:, 0] + normal[:, 1]
    mean = fn[contact].mean()
    worst, crossing, strong = 0.0, 0, 0
    for (a, b), is_contact, f in zip(d["pair_ids"], contact, fn):
        if not is_contact or f < mean:
            continue
        i, j = index[int(a)], index[int(b)]
        sep = le_separation(d, i, j)
        near_i, near_j = wrap(d, d["pos"][i] - sep / 4), wrap(d, d["pos"][j] + sep / 4)
        worst = max(worst, np.max(pixel(img, cell, d, *near_i)), np.max(pixel(img, cell, d, *near_j)))
        strong += 1
        raw = d["pos"][i] - d["pos"][j]
        crossing += bool(abs(raw[0]) > d["lx"] / 2 or abs(raw[1]) > d["ly"] / 2)
    check(strong > 0 and crossing > 0 and worst <= TOLERANCE,
          f"each of the {strong} strong contacts ({crossing} across an edge) is a black line near both "
          f"ends (largest level {worst:.1f})")
    sample14 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "run-schema-1.4.h5")
    r = run([tool, sample14, "--contacts", "--out", "old.png"])
    check(r.returncode == 1 and "run-schema-1.4.h5" in r.stderr and "schema 1.4" in r.stderr
          and r.stderr.count("\n") == 1 and not os.path.exists("old.png"),
          f"--contacts on a 1.4 file: {r.stderr.strip()}")
    r = run([tool, sample14, "--out", "old.png"])
    check(r.returncode == 0 and os.path.exists("old.png"), "... which renders without --contacts")


def check_panel_and_frames(check, tool):
    r, info = render(tool, ["--panel", "r.h5", "dry.h5", "--size", "300", "--out", "panel.png"])
    check.require(r.returncode == 0, "--panel r.h5 dry.h5", r.stderr)
    img = read_png("panel.png")
    panels = info[0]["panels"]
    check([(p["row"], p["column"], p["field"], p["file"]) for p in panels]
          == [(r_, c, f, run_) for r_, f in enumerate(("pressure", "torque", "spin"))
              for c, run_ in enumerate(("r.h5", "dry.h5"))] and img.shape[:2] == (info[0]["height"], info[0]["width"]),
          "--panel: rows pressure, torque, spin; one column per run")
    worst = 0.0
    for p in panels:
        d = frame_data(p["file"], 4)
        worst = max(worst, centres_match(img, p["cell"], d, expected(p["field"], d))[0])
    check(worst <= TOLERANCE, f"... every panel's centres have their run's colours (largest difference {worst:.1f})")

    # Titles wider than their column (--size 120) are shrunk to leave half a gap between them: the
    # title band is white across the middle of the gap between the columns, and inked above each.
    r, info = render(tool, ["--panel", "r.h5", "dry.h5", "--size", "120", "--out", "narrow.png"])
    img = read_png("narrow.png")
    c0, c1 = info[0]["panels"][0]["cell"], info[0]["panels"][1]["cell"]
    right0 = c0["left"] + info[0]["panels"][0]["box"]["lx"] * c0["scale"]
    mid = int(round(0.5 * (right0 + c1["left"])))
    band = img[MARGIN:MARGIN + TITLE, :, :3]
    inked = [np.min(band[:, int(c["left"]) + 5:int(c["left"] + 110)]) < 0.5 for c in (c0, c1)]
    check(r.returncode == 0 and np.min(band[:, mid - 2:mid + 3]) > 0.95 and all(inked),
          f"--panel --size 120: the shrunk column titles keep the gap between them white "
          f"(x {mid - 2} to {mid + 2}: darkest {np.min(band[:, mid - 2:mid + 3]):.2f}) and are drawn")

    os.makedirs("movie", exist_ok=True)
    r, info = render(tool, ["r.h5", "--frames", "1:last", "--size", "200", "--out", "movie/f_%03d.png"])
    names = sorted(os.listdir("movie"))
    check(r.returncode == 0 and names == [f"f_{k:03d}.png" for k in range(1, 5)],
          f"--frames 1:last writes one PNG per frame named by its index ({names})")
    frames = [frame_data("r.h5", k) for k in range(1, 5)]
    largest = max(np.sqrt(np.mean(f["p"] ** 2)) for f in frames)
    check(info is not None and all(abs(rec["panels"][0]["divisor"] - largest) < 1e-12 * largest for rec in info),
          f"... all on one scale, the largest p_rms of the frames ({largest:.4g})")
    worst = 0.0
    for rec, d in zip(info or [], frames):
        colours = expected("pressure", d, p_rms=largest)
        worst = max(worst, centres_match(read_png(rec["out"]), rec["panels"][0]["cell"], d, colours)[0])
    check(worst <= TOLERANCE, f"... and their colours are p_i / (largest p_rms) (largest difference {worst:.1f})")


if __name__ == "__main__":
    sys.exit(main())
