#!/usr/bin/env python3
"""Single-particle distributions from dem-dist JSON: (a) the PDF of the particle pressure
p_i/p_rms (negative: tension), (b) the PDF of the torque tau_i/tau_rms, both on a log scale, and
(c) the CDF of the spin amplitude |omega_i|/(rate/2) on a log axis, with a dotted line at the
affine rotation rate 1. One curve per dem-dist record: every record of every JSON file given, in
order, labelled by --label (one per record) or else by its run file's name.

Usage: distributions.py DIST.json [MORE.json ...] [--label TEXT ...] [--out BASE] [--force]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402
import numpy as np  # noqa: E402

NEEDED = {"pressure_pdf": ("x", "density"), "torque_pdf": ("x", "density"),
          "spin_cdf": ("x", "cdf", "median")}


def missing(rec):
    for key, fields in NEEDED.items():
        part = rec.get(key)
        lacks = [x for x in fields if not isinstance(part, dict) or x not in part]
        if lacks:
            return f"{key}.{lacks[0]}"
    return None


def body():
    ap = ft.arguments(__doc__, "distributions", table_help="dem-dist JSON output")
    ap.add_argument("more", nargs="*", metavar="MORE.json", help="further dem-dist outputs")
    ap.add_argument("--label", action="append", default=[],
                    help="the legend of each record in turn (default: its run file's name)")
    args = ap.parse_args()
    ft.check_outputs(args.out, args.force)
    recs = ft.json_records([args.table] + args.more, "dem-dist", missing)
    labels = ft.record_labels(args.label, recs)
    fig, (pa, ta, sa) = ft.grid(3, 3, width=3.4, height=2.8)
    for k, (path, rec) in enumerate(recs):
        label = labels[k]
        colour = f"C{k % 10}"
        for ax, key in ((pa, "pressure_pdf"), (ta, "torque_pdf")):
            x = np.asarray(rec[key]["x"], float)
            d = np.asarray(rec[key]["density"], float)
            m = d > 0  # a log axis: empty bins are not drawn
            ax.plot(x[m], d[m], color=colour, lw=1, marker=".", ms=2, label=label)
        x = np.asarray(rec["spin_cdf"]["x"], float)
        c = np.asarray(rec["spin_cdf"]["cdf"], float)
        sa.step(x, c, where="post", color=colour, lw=1,
                label=f"{label} (median {rec['spin_cdf']['median']:.3g})"
                if rec["spin_cdf"]["median"] is not None else label)
    pa.set_xlabel(r"$p_i^{\rm (c)}/p_{\rm rms}$")
    pa.set_ylabel("PDF")
    ta.set_xlabel(r"$\tau_i/\tau_{\rm rms}$")
    ta.set_ylabel("PDF")
    for ax in (pa, ta):
        ax.set_yscale("log")
    sa.set_xscale("log")
    sa.set_xlim(1e-2, 20)
    sa.set_ylim(0, 1.02)
    sa.axvline(1.0, color="0.5", ls=":", lw=0.8)
    sa.set_xlabel(r"$|\omega_i|/(\dot\gamma/2)$")
    sa.set_ylabel("CDF")
    for ax, tag in ((pa, "(a)"), (ta, "(b)"), (sa, "(c)")):
        ax.set_title(tag, loc="left", fontsize=9)
    pa.legend(fontsize=6)
    sa.legend(fontsize=6)
    fig.tight_layout()
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("distributions.py", body))
