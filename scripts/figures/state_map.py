#!/usr/bin/env python3
"""State maps: the normalised mean spin Omega (top row) and the torque-sign correlation C_tau
(bottom row) in the (shear rate, packing fraction) plane, one column per attraction strength;
each run is a square coloured by its value (a run whose statistic is NaN is drawn grey and
crossed). Omega's colour scale runs from 0 to max(1.2, the largest value); C_tau's is symmetric
about 0 (blue negative, red positive).

Usage: state_map.py TABLE.csv [--out BASE] [--force] [--allow-mixed-N]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402
import numpy as np  # noqa: E402

MAPS = (("mean_spin_ratio", r"mean spin $\Omega$", "viridis"),
        ("torque_sign_correlation", r"$C_\tau$", "RdBu_r"))


def limits(name, values):
    finite = [v for v in values if math.isfinite(v)]
    if name == "mean_spin_ratio":
        return 0.0, max([1.2] + finite)
    span = max([0.05] + [abs(v) for v in finite])
    return -span, span


def body():
    args = ft.arguments(__doc__, "state_map").parse_args()
    ft.check_outputs(args.out, args.force)
    rows = ft.read_table(args.table, [name for name, *_ in MAPS])
    panels = ft.curves(rows, ("attraction",), args.allow_mixed_n, what="state-map panel")
    strengths = sorted(a for (a,) in panels)
    fig, axes = ft.grid(len(MAPS) * len(strengths), len(strengths), width=2.8, height=2.5,
                        sharex=True, sharey=True)
    for i, (name, label, cmap) in enumerate(MAPS):
        lo, hi = limits(name, [r[name] for r in rows])
        image = None
        for j, a in enumerate(strengths):
            ax = axes[i * len(strengths) + j]
            members = panels[(a,)]
            x = np.array([r["shear-rate"] for r in members])
            y = np.array([r["phi"] for r in members])
            v = np.array([r[name] for r in members])
            ok = np.isfinite(v)
            image = ax.scatter(x[ok], y[ok], c=v[ok], cmap=cmap, vmin=lo, vmax=hi, marker="s",
                               s=90, edgecolors="0.3", linewidths=0.4)
            if (~ok).any():
                ax.scatter(x[~ok], y[~ok], c="0.8", marker="s", s=90, edgecolors="0.3",
                           linewidths=0.4)
                ax.scatter(x[~ok], y[~ok], c="k", marker="x", s=20)
            ax.set_xscale("log")
            ax.margins(x=0.15, y=0.15)
            if i == 0:
                ax.set_title(ft.attraction_label(a), fontsize=9)
            if i == len(MAPS) - 1:
                ax.set_xlabel(ft.RATE_LABEL)
            if j == 0:
                ax.set_ylabel(ft.PHI_LABEL)
        bar = fig.colorbar(image, ax=axes[i * len(strengths):(i + 1) * len(strengths)],
                           shrink=0.9)
        bar.set_label(label)
    ft.save(fig, args.out, args.force)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("state_map.py", body))
