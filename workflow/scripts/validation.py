#!/usr/bin/python3
"""The reproduction table of docs/validation.md from a validation sweep's products.

    validation.py --table results/validation/table.csv --profiles results/validation/profiles
                  --collapse validation/shear-start/collapse-bins.csv --out SECTION.md
                  [--splice docs/validation.md] [--products DIR]

Reads dem-collect's table (window means, blocking errors, blocks), dem-profile's JSON of each point
(the band widths) and the strain bins of the collapse runs (validation/shear-start/strain_bins.py
--csv), and writes the section: for each of the paper's statements, its value, ours with the error
and how it was computed, and a verdict. --splice puts the section into a markdown file between the
lines `<!-- BEGIN reproduction -->` and `<!-- END reproduction -->` (the rest of the file is kept as
it is; a file without both markers is refused). --products copies the table, the section and the
--copy files (per-point statistics and figures, into DIR/stats and DIR/figures) into DIR: the small
products a commit keeps (not the run files).

Errors are standard errors of the window mean by blocking (dem-stats); an error whose blocking
found no plateau is a lower bound. A fitted exponent's error is the
weighted least-squares standard error, scaled by sqrt(chi^2/dof) where that exceeds 1.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys

BEGIN, END = "<!-- BEGIN reproduction -->", "<!-- END reproduction -->"
PAPER_BAGNOLD = 2.0
PAPER_PLATEAU = 5.6e-5  # sigma_xy at phi 0.75, a = 1e-3, rate 5e-6 (the paper's stress budget)


def fail(msg):
    print(f"validation.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def read_table(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no rows")
    for r in rows:
        for k in ("phi", "attraction", "shear-rate", "N"):
            if k not in r:
                fail(f"{path}: no column '{k}' (not a dem-collect table?)")
        if r.get("complete") != "1":
            fail(f"{path}: the run {r['file']} is not complete")
    return rows


class Value:
    """A window mean with its blocking error; `bound`: the error is a lower bound."""

    def __init__(self, row, name):
        self.mean = float(row[name])
        self.error = float(row[f"{name}_error"])
        self.blocks = int(float(row[f"{name}_blocks"]))

    def fmt(self, digits=3):
        return f"{self.mean:.{digits}g} ± {self.error:.1g}"


def key(r):
    return (round(float(r["phi"]), 6), float(r["attraction"]), float(r["shear-rate"]))


def weighted_fit(xs, ys, sigmas):
    """y = a x + b by weighted least squares: (a, err_a, chi2, dof)."""
    w = [1.0 / s ** 2 for s in sigmas]
    sw = sum(w)
    sx = sum(wi * x for wi, x in zip(w, xs))
    sy = sum(wi * y for wi, y in zip(w, ys))
    sxx = sum(wi * x * x for wi, x in zip(w, xs))
    sxy = sum(wi * x * y for wi, x, y in zip(w, xs, ys))
    det = sw * sxx - sx * sx
    a = (sw * sxy - sx * sy) / det
    b = (sxx * sy - sx * sxy) / det
    err = math.sqrt(sw / det)
    chi2 = sum(wi * (y - a * x - b) ** 2 for wi, x, y in zip(w, xs, ys))
    dof = len(xs) - 2
    if dof > 0 and chi2 / dof > 1:
        err *= math.sqrt(chi2 / dof)
    return a, err, chi2, dof


def bagnold(rows):
    dry = [r for r in rows if float(r["attraction"]) == 0.0]
    phis = sorted({key(r)[0] for r in dry if key(r)[0] < 0.8})
    lines = []
    for phi in phis:
        pts = sorted((r for r in dry if key(r)[0] == phi), key=lambda r: key(r)[2])
        pts = [r for r in pts if 5e-4 - 1e-12 <= key(r)[2] <= 5e-3 + 1e-12]
        if len(pts) < 3:
            continue
        s = [Value(r, "shear_stress") for r in pts]
        xs = [math.log(key(r)[2]) for r in pts]
        ys = [math.log(v.mean) for v in s]
        a, err, chi2, dof = weighted_fit(xs, ys, [v.error / v.mean for v in s])
        rates = ", ".join(f"{key(r)[2]:g}" for r in pts)
        local = ", ".join(f"{(ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]):.2f}" for k in range(len(xs) - 1))
        stresses = ", ".join(v.fmt() for v in s)
        dev = (a - PAPER_BAGNOLD) / err
        verdict = ("agrees (within 2 standard errors)" if abs(dev) <= 2 else
                   f"differs: {a - PAPER_BAGNOLD:+.2f} ({dev:+.1f} standard errors)")
        lines.append(f"| Bagnold exponent, dry, phi = {phi:g} | 2 | {a:.3f} ± {err:.2g} "
                     f"(chi²/dof {chi2:.2g}/{dof}; rates {rates}; sigma_xy {stresses}; local exponents "
                     f"between neighbouring rates {local}) | {verdict} |")
    return lines


def coincidence(rows):
    lines = []
    for phi in sorted({key(r)[0] for r in rows if key(r)[0] >= 0.8}):
        for rate in sorted({key(r)[2] for r in rows if key(r)[0] == phi}):
            pts = sorted((r for r in rows if key(r)[0] == phi and key(r)[2] == rate),
                         key=lambda r: key(r)[1])
            if len(pts) < 2 or key(pts[0])[1] != 0.0:
                continue
            s = {key(r)[1]: Value(r, "shear_stress") for r in pts}
            d = s[0.0]
            spread = max(abs(v.mean - d.mean) / d.mean for v in s.values())
            sig = max(abs(v.mean - d.mean) / math.hypot(v.error, d.error) for a, v in s.items() if a)
            vals = "; ".join(f"a = {a:g}: {v.fmt()}" for a, v in s.items())
            verdict = (f"coincide: the attractions move sigma_xy by at most {100 * spread:.1f} % "
                       f"({sig:.1f} combined errors)")
            lines.append(f"| flow curves coincide, phi = {phi:g}, rate {rate:g} | nearly coincide | "
                         f"{vals} | {verdict} |")
    return lines


CONVERGED = 0.10  # a cohesive value within 10 % of the dry one counts as converged


def convergence(rows):
    """sigma_xy, z, tau_rms, Omega, C_tau of the cohesive systems against the dry ones at phi 0.75
    (the paper: the flow curves and these converge at high rates), and per attraction the trend
    of the largest relative difference over the rates."""
    lines = []
    names = [("shear_stress", "sigma_xy"), ("coordination", "z"), ("torque_rms", "tau_rms"),
             ("mean_spin_ratio", "Omega"), ("torque_sign_correlation", "C_tau")]
    phi = 0.75
    rates = sorted({key(r)[2] for r in rows if key(r)[0] == phi and key(r)[1] > 0})
    trend = {}
    for rate in rates:
        pts = {key(r)[1]: r for r in rows if key(r)[0] == phi and key(r)[2] == rate}
        if 0.0 not in pts:
            continue
        for a in sorted(x for x in pts if x > 0):
            cells, worst = [], (0.0, "", 0.0)
            for col, label in names:
                v, d = Value(pts[a], col), Value(pts[0.0], col)
                rel = (v.mean - d.mean) / abs(d.mean) if d.mean else float("nan")
                sig = abs(v.mean - d.mean) / math.hypot(v.error, d.error)
                if abs(rel) > abs(worst[0]):
                    worst = (rel, label, sig)
                cells.append(f"{label} {v.fmt()} (dry {d.fmt()}, {100 * rel:+.0f} %)")
            rel, label, sig = worst
            what = f"largest difference {label} {100 * rel:+.0f} % ({sig:.1f} combined errors)"
            verdict = (f"converged: within {100 * CONVERGED:.0f} % of dry; {what}"
                       if abs(rel) <= CONVERGED else f"not converged: {what}")
            trend.setdefault(a, []).append((rate, abs(rel)))
            lines.append(f"| high rates: a = {a:g} against dry, phi = {phi:g}, rate {rate:g} | "
                         f"converge to dry | {'; '.join(cells)} | {verdict} |")
    for a, t in sorted(trend.items()):
        if len(t) < 2:
            continue
        shrinks = all(y[1] <= x[1] for x, y in zip(t, t[1:]))
        path = " → ".join(f"{100 * d:.0f} % at {g:g}" for g, d in t)
        if all(d <= CONVERGED for _, d in t):
            verdict = f"within {100 * CONVERGED:.0f} % of dry at every rate"
        else:
            verdict = "converging" if shrinks else "not monotonic"
        lines.append(f"| high rates: a = {a:g}, the largest difference from dry against the rate | "
                     f"shrinks with the rate | {path} | {verdict} |")
    return lines


def attractive_share(rows):
    lines = []
    for r in sorted(rows, key=key):
        phi, a, rate = key(r)
        if a != 1e-3 or phi != 0.75:
            continue
        att, tot = Value(r, "shear_stress_attractive"), Value(r, "shear_stress")
        share = att.mean / tot.mean
        err = abs(share) * math.hypot(att.error / att.mean if att.mean else 0, tot.error / tot.mean)
        lines.append(f"| attractive part of sigma_xy, a = 1e-3, phi = 0.75, rate {rate:g} | "
                     f"0.21 at rate 5e-6 (1.2e-5 of 5.6e-5) | {att.fmt()} of "
                     f"{tot.fmt()}: {share:.3g} ± {err:.1g} | not the plateau: the paper's value "
                     f"is at rate 5e-6 |")
    return lines


def ratio(v, d):
    """v/d with its error from both relative errors (independent runs)."""
    q = v.mean / d.mean
    return q, abs(q) * math.hypot(v.error / v.mean, d.error / d.mean)


def sign(v):
    """'+', '-' or '0' (zero within 2 standard errors)."""
    return "0" if abs(v.mean) <= 2 * v.error else ("+" if v.mean > 0 else "-")


def lowrate(rows, profiles=None):
    """The paper's low-rate statements from the rows of the low-rate sweep's table
    (workflow/sweeps/lowrate.yaml: rates above the paper's 5e-6, sizes side by side), one row per
    statement and rate with every N, and the band widths of its runs from the folder `profiles`
    (dem-profile JSON)."""
    if not rows:
        return []
    at = {(key(r), int(r["N"])): r for r in rows}
    ns = sorted({int(r["N"]) for r in rows})
    lines = []

    def pair(phi, a, rate):
        """The (cohesive, dry) rows of each N at (phi, rate) that has both."""
        return [(n, at[((phi, a, rate), n)], at[((phi, 0.0, rate), n)]) for n in ns
                if ((phi, a, rate), n) in at and ((phi, 0.0, rate), n) in at]

    def statement(label, phi, a, paper, cell, verdict):
        """A row per rate: `cell(cohesive, dry)` gives each N's text and datum, `verdict` reads
        the list of (N, datum)."""
        for rate in sorted({key(r)[2] for r in rows if key(r)[0] == phi}):
            got = [(n,) + cell(c, d) for n, c, d in pair(phi, a, rate)]
            if got:
                cells = "; ".join(f"N = {n}: {text}" for n, text, _ in got)
                lines.append(f"| low rates: {label}, phi = {phi:g}, rate {rate:g} | {paper} | "
                             f"{cells} | {verdict([(n, x) for n, _, x in got])} |")

    def z_apart(c, d):
        zc, zd = Value(c, "coordination"), Value(d, "coordination")
        q, qe = ratio(zd, zc)
        return f"dry {zd.fmt()}, a = 1e-3 {zc.fmt()} (ratio {q:.2f} ± {qe:.1g})", q

    def far_below(got):
        worst = max(q for _, q in got)
        return (f"far below: the dry z is at most {worst:.2f} of the cohesive one (paper 0.08)"
                if worst < 0.5 else f"not far below: ratio up to {worst:.2f} (paper 0.08)")

    def signs(c, d):
        cc, cd = Value(c, "torque_sign_correlation"), Value(d, "torque_sign_correlation")
        return f"dry {cd.fmt()}, a = 1e-3 {cc.fmt()}", (sign(cd), sign(cc))

    def opposite(got):
        if all(s == ("+", "-") for _, s in got):
            return "agrees: dry > 0 and cohesive < 0 at every N"
        return "differs: signs (dry, cohesive; 0 within 2 errors) " + ", ".join(
            f"N = {n} ({a}, {b})" for n, (a, b) in got)

    def branches(c, d):
        zc, zd = Value(c, "coordination"), Value(d, "coordination")
        sc, sd = Value(c, "shear_stress"), Value(d, "shear_stress")
        (qz, qze), (qs, qse) = ratio(zc, zd), ratio(sc, sd)
        return (f"z dry {zd.fmt()}, a = 1e-5 {zc.fmt()} (ratio {qz:.2f} ± {qze:.1g}); sigma_xy "
                f"dry {sd.fmt()}, a = 1e-5 {sc.fmt()} (ratio {qs:.2f} ± {qse:.1g})", (qz, qs))

    def high_branch(got):
        """The branches by z (the paper's: 1.6 against 3.1); sigma_xy, noisier, reported beside."""
        ratios = ", ".join(f"N = {n}: z x{qz:.2f}, sigma_xy x{qs:.2f}" for n, (qz, qs) in got)
        if all(qz >= 1.5 and qs >= 1.5 for _, (qz, qs) in got):
            return f"agrees: a = 1e-5 on the high-stress branch at every N ({ratios})"
        if all(abs(qz - 1) <= 0.1 for _, (qz, _) in got):
            return (f"differs: both on one branch, z of a = 1e-5 within 10 % of dry at every N "
                    f"(the paper's ratio 1.9; {ratios})")
        return f"in between: {ratios}"

    def share(c, _):
        att, tot = Value(c, "shear_stress_attractive"), Value(c, "shear_stress")
        q, qe = ratio(att, tot)
        return f"{att.fmt()} of {tot.fmt()}: {q:.3g} ± {qe:.1g}", (q, qe)

    def near(paper, what):
        """The verdict on values (q, error) against a value read off the paper's figure (two
        digits: its own error is some per cent): within 2 errors, within 10 %, or not."""
        def verdict(got):
            if all(abs(q - paper) <= 2 * qe for _, (q, qe) in got):
                return "agrees within 2 errors at every N"
            worst = max(abs(q - paper) / paper for _, (q, _) in got)
            values = ", ".join(f"{q:.2g}" for _, (q, _) in got)
            if worst <= 0.10:
                return f"agrees within 10 % at every N ({values} against {paper:g})"
            return f"differs: {values} against {paper:g} ({what})"
        return verdict

    def stress(c, _):
        v = Value(c, "shear_stress")
        return f"{v.fmt()} ({v.mean / PAPER_PLATEAU:.2f} of the paper's)", (v.mean, v.error)

    statement("z dry far below a = 1e-3", 0.75, 1e-3, "0.19 against about 2.4 (rate 5e-6)",
              z_apart, far_below)
    statement("C_tau > 0 dry, < 0 at a = 1e-3", 0.75, 1e-3, "> 0 and < 0 (rate 5e-6)", signs,
              opposite)
    statement("the weakest attraction selects the high-stress branch", 0.805, 1e-5,
              "z about 1.6 dry against 3.1 at a = 1e-5 (rate 5e-6)", branches, high_branch)
    statement("attractive part of sigma_xy, a = 1e-3", 0.75, 1e-3,
              "0.21 at rate 5e-6 (1.2e-5 of 5.6e-5)", share,
              near(0.21, "the paper's is at 5e-6, on the plateau"))
    statement("the yield-stress plateau of sigma_xy, a = 1e-3", 0.75, 1e-3,
              f"{PAPER_PLATEAU:g} at rate 5e-6, flat below 1e-4", stress,
              near(PAPER_PLATEAU, "the paper's is at 5e-6"))
    return lines + localisation(rows, profiles, "the low-rate runs")


def collapse(path):
    if not path:
        return []
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    lines = []
    for start in ("rest", "affine"):
        bins = [r for r in rows if r["start"] == start]
        if not bins:
            continue
        r = bins[-1]  # the last strain bin
        omega, oerr = float(r["Omega"]), float(r["Omega_error"])
        sxy, serr = float(r["sigma_xy"]), float(r["sigma_xy_error"])
        if omega < 0.2 and sxy < 0.1 * PAPER_PLATEAU:
            verdict = "collapsed"
        else:
            verdict = (f"no collapse by strain {r['strain'].split(':')[-1]}: Omega "
                       f"{omega / 0.05:.0f} times the paper's, sigma_xy {sxy / PAPER_PLATEAU:.2g} "
                       f"times the paper's plateau (the collapse would be about 0.01)")
        lines.append(
            f"| collapse, phi = 0.75, a = 1e-3, rate 2e-4, start {start}, strain {r['strain']} | "
            f"sigma_xy about 1e-2 of the low-rate plateau ({PAPER_PLATEAU:g} at rate 5e-6), "
            f"Omega about 0.05, median abs(omega)/(rate/2) about 0.06, z finite | "
            f"sigma_xy {sxy:.3g} ± {serr:.1g}, Omega {omega:.3g} ± {oerr:.1g}, median "
            f"{float(r['median_spin']):.3g}"
            + (f" ± {float(r['median_spin_error']):.1g}" if r.get("median_spin_error") else "")
            + f", z {float(r['z']):.3g} ± {float(r['z_error']):.1g}, "
            f"w90 {float(r['w90']):.2f} ly | {verdict} |")
    return lines


def point_name(row):
    """The point's name: its run file's name without .h5 (the products' file names)."""
    return os.path.splitext(os.path.basename(row["file"]))[0]


def point_json(folder, row, keys, what):
    """One value of the point's product FOLDER/NAME.json (a tool's --out: a list of one record),
    by the path of keys; a missing file or field is refused, naming the file and `what`."""
    path = os.path.join(folder, point_name(row) + ".json")
    try:
        with open(path) as f:
            value = json.load(f)[0]
        for k in keys:
            value = value[k]
    except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
        fail(f"{path}: {what} ({e})")
    return value


def localisation(rows, folder, what="the sweep's runs"):
    """The band widths of every point: an affine start is meant to stay homogeneous."""
    if not folder:
        return []
    w90 = {point_name(r): point_json(folder, r, ("checks", "localization", "w90_over_ly"),
                                     "no band width") for r in rows}
    banded = sorted(n for n, w in w90.items() if w < 0.7)
    verdict = ("every run homogeneous" if not banded else
               f"banded: {', '.join(f'{n} ({w90[n]:.2f})' for n in banded)}")
    return [f"| localisation of {what} (w90/ly: the narrowest band with 90 % of the "
            f"velocity jump; 0.9 for affine flow) | (not reported) | {min(w90.values()):.2f} to "
            f"{max(w90.values()):.2f} over {len(w90)} runs | {verdict} |"]


def plateaus(rows, folder):
    """How many runs' sigma_xy errors found a blocking plateau (dem-stats JSON), or None."""
    if not folder:
        return None
    found = sum(bool(point_json(folder, r, ("observables", "shear_stress", "plateau"),
                                "no statistics")) for r in rows)
    return found


def sizes_and_windows(rows):
    """The runs' N and strain windows, as the section's head lists them."""
    n = ", ".join(map(str, sorted({int(r["N"]) for r in rows})))
    windows = ", ".join(f"{a:g}:{b:g}" for a, b in sorted(
        {(float(r["window_start"]), float(r["window_end"])) for r in rows}))
    return n, windows


def section(rows, profiles, collapse_csv, stats=None, lowrate_csv=None, lowrate_profiles=None):
    n, windows = sizes_and_windows(rows)
    blocks = [int(float(r["shear_stress_blocks"])) for r in rows]
    plateau = plateaus(rows, stats)
    low = read_table(lowrate_csv) if lowrate_csv else []
    body = bagnold(rows) + coincidence(rows) + convergence(rows) + attractive_share(rows)
    body += collapse(collapse_csv) + localisation(rows, profiles) + lowrate(low, lowrate_profiles)
    head = [
        BEGIN,
        "",
        f"Generated by the workflow's `validation` rule from {len(rows)} runs "
        f"(N = {n}; strain windows {windows}; {min(blocks)} to {max(blocks)} "
        "independent blocks of sigma_xy per run). Errors: standard errors of the window mean by "
        "blocking; exponents by weighted least squares of ln sigma_xy on ln rate."
        + ("" if plateau is None else
           f" The blocking of sigma_xy found a plateau in {plateau} of {len(rows)} runs; elsewhere "
           "the error is a lower bound."),
        "",
        "| statement | paper | ours | verdict |",
        "|---|---|---|---|",
    ]
    if low:
        low_n, low_windows = sizes_and_windows(low)
        head[2] += (f" The low-rate rows come from the low-rate sweep's {len(low)} runs (N = "
                    f"{low_n} side by side, the size check; strain windows {low_windows}).")
    tail = ["", END]
    return "\n".join(head + body + tail) + "\n"


def spliceable(path):
    """The file's text and its section's bounds; refused (one line, exit 1) without the markers."""
    try:
        old = open(path).read()
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    i, j = old.find(BEGIN), old.find(END)
    if i < 0 or j < i:
        fail(f"{path}: no '{BEGIN}' ... '{END}' section to replace")
    return old, i, j


def splice(path, text):
    old, i, j = spliceable(path)
    new = old[:i] + text.rstrip("\n") + old[j + len(END):]
    if new != old:
        tmp = f"{path}.tmp-{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(new)
        os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--table", required=True)
    ap.add_argument("--profiles", help="folder of dem-profile JSON, one per point")
    ap.add_argument("--stats", help="folder of dem-stats JSON, one per point")
    ap.add_argument("--collapse", help="the collapse runs' strain bins (strain_bins.py --csv)")
    ap.add_argument("--lowrate", help="the low-rate sweep's dem-collect table (two sizes)")
    ap.add_argument("--lowrate-profiles", help="folder of the low-rate runs' dem-profile JSON")
    ap.add_argument("--out", required=True)
    ap.add_argument("--splice")
    ap.add_argument("--products")
    ap.add_argument("--copy", nargs="*", default=[], help="more files to copy into --products")
    a = ap.parse_args()
    rows = read_table(a.table)
    if a.splice:
        spliceable(a.splice)  # refused before anything is written
    text = section(rows, a.profiles, a.collapse, a.stats, a.lowrate, a.lowrate_profiles)
    tmp = f"{a.out}.tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, a.out)
    if a.splice:
        splice(a.splice, text)
    if a.products:
        os.makedirs(a.products, exist_ok=True)
        shutil.copyfile(a.table, os.path.join(a.products, "table.csv"))
        shutil.copyfile(a.out, os.path.join(a.products, "validation.md"))
        for f in a.copy:
            sub = os.path.join(a.products, os.path.basename(os.path.dirname(f)))
            os.makedirs(sub, exist_ok=True)
            shutil.copyfile(f, os.path.join(sub, os.path.basename(f)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
