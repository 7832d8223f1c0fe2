#!/usr/bin/env python3
"""Coarse-grained profiles across the gradient direction from dem-profile JSON: (a) the velocity
V_x(y)/(rate ly), whose straight diagonal is affine flow and whose step is a shear band; (b) the
local spin ratio -2 omega(y)/shear_rate(y), the paper's Omega measured against the local shear
rate (drawn where the local rate is at least a tenth of the mean: outside a band it is noise over
nothing), and, dashed, -2 omega(y)/rate against the mean rate; (c) the packing fraction phi(y).
y in units of ly, measured from the box's bottom. One curve per dem-profile record: every record
of every JSON file given, in order, labelled by --label (one per record) or by its run file's name.

Usage: profiles.py PROFILE.json [MORE.json ...] [--label TEXT ...] [--out BASE] [--force]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402
import numpy as np  # noqa: E402

NEEDED = ("y", "V_x", "shear_rate", "omega", "phi", "ly", "shear_velocity")


def missing(rec):
    return next((x for x in NEEDED if rec.get(x) is None), None)


def body():
    ap = ft.arguments(__doc__, "profiles", table_help="dem-profile JSON output")
    ap.add_argument("more", nargs="*", metavar="MORE.json", help="further dem-profile outputs")
    ap.add_argument("--label", action="append", default=[],
                    help="the legend of each record in turn (default: its run file's name)")
    args = ap.parse_args()
    ft.check_outputs(args.out, args.force)
    recs = ft.json_records([args.table] + args.more, "dem-profile", missing)
    labels = ft.record_labels(args.label, recs)
    fig, (va, oa, pa) = ft.grid(3, 3, width=3.2, height=2.8)
    for k, (path, rec) in enumerate(recs):
        label = labels[k]
        colour = f"C{k % 10}"
        ly = float(rec["ly"])
        rate = float(rec["shear_velocity"]) / ly
        y = np.asarray(rec["y"], float)
        y = (y - y.min() + 0.5 * (y[1] - y[0])) / ly if len(y) > 1 else y / ly
        vx = np.asarray(rec["V_x"], float)
        local = np.asarray(rec["shear_rate"], float)
        omega = np.asarray(rec["omega"], float)
        va.plot(vx / (rate * ly), y, color=colour, lw=1, label=label)
        ratio = np.full_like(omega, np.nan)
        m = np.abs(local) >= 0.1 * abs(rate)
        ratio[m] = -2.0 * omega[m] / local[m]
        oa.plot(ratio, y, color=colour, lw=1, label=label)
        oa.plot(-2.0 * omega / rate, y, color=colour, lw=0.8, ls="--")
        pa.plot(np.asarray(rec["phi"], float), y, color=colour, lw=1, label=label)
    va.plot([-0.5, 0.5], [0, 1], color="0.5", ls=":", lw=0.8)  # affine flow about the centre
    va.set_xlabel(r"$V_x/(\dot\gamma L_y)$")
    oa.axvline(1.0, color="0.5", ls=":", lw=0.8)
    oa.set_xlabel(r"$-2\omega(y)/\dot\gamma(y)$ (dashed: $/\dot\gamma$)")
    pa.set_xlabel(r"$\phi(y)$")
    for ax, tag in ((va, "(a)"), (oa, "(b)"), (pa, "(c)")):
        ax.set_ylabel(r"$y/L_y$")
        ax.set_ylim(0, 1)
        ax.set_title(tag, loc="left", fontsize=9)
    va.legend(fontsize=6)
    fig.tight_layout()
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("profiles.py", body))
