"""What the figure scripts share: reading the dem-collect table (or dem-dist, dem-profile JSON), grouping rows
into curves, the paper's symbols, signed values on log axes, units, and writing PNG and PDF.

The contract every script keeps:
* headless (matplotlib's Agg backend), /usr/bin/python3 with matplotlib and numpy only;
* bad input (a missing file, an empty table, a missing column, no complete row) is one line on
  standard error, "SCRIPT: error: WHAT", and exit status 1; bad usage is argparse's, status 2;
* the figure goes to BASE.png and BASE.pdf (--out BASE, default the script's name in the current
  directory); an existing output is refused unless --force;
* a curve (fixed phi and attraction, or a state-map panel) through runs of different N is
  refused unless --allow-mixed-N: finite-size effects would read as a rate dependence;
* rows with complete = 0 (dem-collect --mark-incomplete) are left out, with a note on stderr.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KEY = ("phi", "attraction", "shear-rate", "N")
RATE_LABEL = r"shear rate $\dot\gamma$ [$\sqrt{k_n/m_0}$]"
STRESS_LABEL = r"$\sigma_{xy}$ [$k_n$]"
PHI_LABEL = r"packing fraction $\varphi$"

# The paper's symbols by attraction strength (black circles, blue squares, red triangles,
# magenta diamonds); other strengths take the next of a fixed cycle.
PAPER_STYLE = {0.0: ("k", "o"), 1e-5: ("tab:blue", "s"), 1e-4: ("tab:red", "^"),
               1e-3: ("m", "D")}
EXTRA_STYLE = [("tab:green", "v"), ("tab:orange", "P"), ("tab:brown", "X"), ("tab:cyan", "*")]


class FigureError(Exception):
    """Bad input: printed as one line, exit status 1."""


def arguments(doc, name, table_help="the CSV table dem-collect wrote"):
    """The options every script takes: TABLE, --out BASE, --force, --allow-mixed-N."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table", metavar="TABLE", help=table_help)
    ap.add_argument("--out", metavar="BASE", default=name,
                    help=f"write BASE.png and BASE.pdf (default: {name})")
    ap.add_argument("--force", action="store_true", help="replace existing outputs")
    ap.add_argument("--dpi", type=float, default=100, help="the PNG's resolution (default 100)")
    ap.add_argument("--allow-mixed-N", dest="allow_mixed_n", action="store_true",
                    help="draw one curve through runs of different N (default: refuse)")
    return ap


def json_records(paths, tool, missing):
    """Every record of every JSON file `tool` wrote (a list of records, or one), in order, as
    (path, record); `missing(record)` names the first field a record lacks (None: complete)."""
    out = []
    for path in paths:
        if not os.path.isfile(path):
            raise FigureError(f"{path}: no such file")
        with open(path) as f:
            try:
                data = json.load(f)
            except json.JSONDecodeError as e:
                raise FigureError(f"{path}: is not JSON ({e}); write it with {tool}")
        if isinstance(data, dict):
            data = [data]
        if not isinstance(data, list) or not data:
            raise FigureError(f"{path}: holds no {tool} record")
        for k, rec in enumerate(data):
            lacks = missing(rec) if isinstance(rec, dict) else "a record"
            if lacks:
                raise FigureError(f"{path}: record {k} has no {lacks} (not a {tool} output?)")
            out.append((path, rec))
    return out


def record_labels(labels, recs):
    """The legend of each record: the --label options (one each), or its run file's name."""
    if labels and len(labels) != len(recs):
        raise FigureError(f"{len(labels)} --label for {len(recs)} records; give one each or none")
    return labels or [os.path.basename(str(rec.get("file", path))) for path, rec in recs]


def main(name, body):
    """Runs body() and turns a FigureError (or an unreadable file) into one line and status 1."""
    try:
        return body()
    except (FigureError, OSError, ValueError, json.JSONDecodeError) as e:
        print(f"{name}: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 1


def number(text):
    """A table cell as a float ('nan' for a missing statistic)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_table(path, columns):
    """The complete rows of a dem-collect table, each a dict of floats (`file` a string), after
    checking that `columns` (and the key) are there."""
    if not os.path.isfile(path):
        raise FigureError(f"{path}: no such table")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        rows = list(reader)
    if not header:
        raise FigureError(f"{path}: is empty (no header; write it with dem-collect)")
    missing = [c for c in list(KEY) + list(columns) if c not in header]
    if missing:
        raise FigureError(f"{path}: has no column {', '.join(missing)} (a dem-collect table has "
                          f"phi, attraction, shear-rate, N and every observable)")
    if not rows:
        raise FigureError(f"{path}: has a header but no rows")
    out = []
    for r in rows:
        row = {k: (v if k == "file" else number(v)) for k, v in r.items() if k is not None}
        out.append(row)
    incomplete = [r for r in out if r.get("complete", 1.0) == 0.0]
    if incomplete:
        print(f"note: {len(incomplete)} incomplete run(s) left out "
              f"({', '.join(str(r.get('file')) for r in incomplete[:3])}"
              f"{', ...' if len(incomplete) > 3 else ''})", file=sys.stderr)
    out = [r for r in out if r.get("complete", 1.0) != 0.0]
    if not out:
        raise FigureError(f"{path}: no complete run (every row has complete = 0)")
    return out


def curves(rows, by, allow_mixed_n, what="curve"):
    """Rows grouped by the columns `by`, each group sorted by shear rate: {key tuple: rows}.
    A group of several N is refused unless allow_mixed_n."""
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[c] for c in by), []).append(r)
    for key, members in groups.items():
        members.sort(key=lambda r: (r["shear-rate"], r["N"]))
        sizes = sorted({int(r["N"]) for r in members})
        if len(sizes) > 1 and not allow_mixed_n:
            label = ", ".join(f"{c} = {v:g}" for c, v in zip(by, key))
            raise FigureError(f"the {what} {label} mixes N = {', '.join(map(str, sizes))} "
                              f"(--allow-mixed-N draws it anyway)")
    return dict(sorted(groups.items()))


def values(rows, column):
    return np.array([r["shear-rate"] for r in rows]), np.array([r[column] for r in rows])


def errors(rows, column):
    """The standard errors of `column` (0 where the table has none: too few samples)."""
    name = column + "_error"
    e = np.array([r.get(name, math.nan) for r in rows], dtype=float)
    return np.where(np.isfinite(e), e, 0.0)


def style(attraction, seen):
    """(colour, marker) of an attraction strength: the paper's for its four, else the next of a
    cycle (`seen` remembers which strength got which)."""
    for a, s in PAPER_STYLE.items():
        if math.isclose(attraction, a, rel_tol=1e-9, abs_tol=0.0) or attraction == a:
            return s
    if attraction not in seen:
        seen[attraction] = EXTRA_STYLE[len(seen) % len(EXTRA_STYLE)]
    return seen[attraction]


def attraction_label(a):
    """f_c = a kn d0 (the parameter table's definition), as the paper labels its curves."""
    if a == 0:
        return r"$f_c = 0$"
    exponent = math.floor(math.log10(abs(a)))
    mantissa = a / 10 ** exponent
    if math.isclose(mantissa, 1.0, rel_tol=1e-9):
        return rf"$f_c = 10^{{{exponent}}}\,k_n d_0$"
    return rf"$f_c = {mantissa:g}\times10^{{{exponent}}}\,k_n d_0$"


def plot_signed(ax, x, y, err, colour, marker, label=None, size=5):
    """Positive values as filled symbols, negative ones by their magnitude as open symbols (as the
    paper's stress budget does), zero and NaN left out; for log axes. Returns whether anything was
    drawn."""
    x, y, err = np.asarray(x, float), np.asarray(y, float), np.asarray(err, float)
    drawn = False
    for sign, face in ((1, colour), (-1, "none")):
        m = np.isfinite(y) & (sign * y > 0)
        if not m.any():
            continue
        ax.errorbar(x[m], sign * y[m], yerr=err[m], color=colour, marker=marker, ms=size,
                    mfc=face, ls="-" if sign > 0 else ":", lw=0.8, capsize=2,
                    label=label if not drawn else None)
        drawn = True
    return drawn


def short_power(v):
    """A tick label m x 10^e in mathtext, m left out when it is 1."""
    exponent = math.floor(math.log10(v) + 1e-9)
    mantissa = v / 10.0 ** exponent
    if math.isclose(mantissa, 1.0, rel_tol=1e-6):
        return rf"$10^{{{exponent}}}$"
    return rf"${mantissa:.2g}\times10^{{{exponent}}}$"


def log_axes(ax, which="xy"):
    """Log scale on the axes named in `which`. Where the data span less than a decade, matplotlib
    labels minor ticks (2, 3, 4 x 10^e) whose labels run into each other: the labels are then at
    1, 2 and 5 x 10^e within the data (on y, at every m x 10^e where that leaves fewer than two),
    minor ticks unlabelled. Call after plotting."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter
    for name in which:
        axis = ax.xaxis if name == "x" else ax.yaxis
        (ax.set_xscale if name == "x" else ax.set_yscale)("log")
        # Axes that share this one's axis share its ticks: the range is that of all of them.
        group = (ax.get_shared_x_axes() if name == "x" else ax.get_shared_y_axes()).get_siblings(ax)
        limits = [(a.dataLim.x0, a.dataLim.x1) if name == "x" else (a.dataLim.y0, a.dataLim.y1)
                  for a in group if np.isfinite(a.dataLim.x0) and np.isfinite(a.dataLim.y0)]
        lo = min((l for l, _ in limits), default=math.nan)
        hi = max((h for _, h in limits), default=math.nan)
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi) or hi / lo >= 10:
            continue
        decades = range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1)
        for mantissas in ((1, 2, 5),) + (((1, 2, 3, 4, 5, 6, 7, 8, 9),) if name == "y" else ()):
            chosen = [m * 10.0 ** e for e in decades for m in mantissas
                      if lo * (1 - 1e-9) <= m * 10.0 ** e <= hi * (1 + 1e-9)]
            if len(chosen) >= 2:
                axis.set_major_locator(FixedLocator(chosen))
                axis.set_major_formatter(FuncFormatter(lambda v, _: short_power(v)))
                axis.set_minor_formatter(NullFormatter())
                break


def grid(n, ncols, width=3.2, height=2.6, **kw):
    """A figure of n panels in rows of at most ncols; returns (figure, list of n axes)."""
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows),
                             squeeze=False, **kw)
    flat = list(axes.flat)
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def check_outputs(base, force):
    """Refuses (FigureError) when BASE.png or BASE.pdf exists, unless force."""
    paths = [base + ".png", base + ".pdf"]
    existing = [p for p in paths if os.path.exists(p)]
    if existing and not force:
        raise FigureError(f"{existing[0]}: exists; refusing to overwrite (--force replaces it)")
    folder = os.path.dirname(os.path.abspath(base))
    if not os.path.isdir(folder):
        raise FigureError(f"{folder}: no such directory for --out")
    return paths


def save(fig, base, force, dpi=100):
    """BASE.png (`dpi` dots per inch) and BASE.pdf, each written to a working copy and renamed,
    so that a failure leaves no half file under the name."""
    png, pdf = check_outputs(base, force)
    for path, fmt in ((png, "png"), (pdf, "pdf")):
        work = path + ".partial"
        fig.savefig(work, format=fmt, dpi=dpi, bbox_inches="tight")
        os.replace(work, path)
    plt.close(fig)
    print(f"wrote {png} and {pdf}", file=sys.stderr)
