#!/usr/bin/env python3
"""State maps: the normalised mean spin Omega (top row) and the torque-sign correlation C_tau
(bottom row) in the (shear rate, packing fraction) plane, one column per attraction strength.
The rates and packing fractions of the whole table make a grid (cell edges half way between
neighbours, in log rate and in phi); each run fills its cell with its value, written in it when
the grid is small; a cell without a run stays white, one whose statistic is NaN grey. Several
runs in one cell (dem-collect --allow-duplicates) show their mean. Omega's colour scale runs from
0 to max(1.2, the largest value); C_tau's is symmetric about 0 (blue negative, red positive).

Usage: state_map.py TABLE.csv [--out BASE] [--force] [--allow-mixed-N]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402
import matplotlib  # noqa: E402
import numpy as np  # noqa: E402

MAPS = (("mean_spin_ratio", r"mean spin $\Omega$", "viridis"),
        ("torque_sign_correlation", r"$C_\tau$", "RdBu_r"))


def limits(name, values):
    finite = [v for v in values if math.isfinite(v)]
    if name == "mean_spin_ratio":
        return 0.0, max([1.2] + finite)
    span = max([0.05] + [abs(v) for v in finite])
    return -span, span


def edges(centres, log):
    """Cell edges around sorted centres: half way between neighbours (geometric for log), the
    outer ones as far out as the nearest inner one (or a fixed width for a single centre)."""
    c = np.log10(centres) if log else np.asarray(centres, float)
    if len(c) == 1:
        half = 0.25 if log else 0.005
        e = np.array([c[0] - half, c[0] + half])
    else:
        mid = 0.5 * (c[1:] + c[:-1])
        e = np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])
    return 10 ** e if log else e


def body():
    args = ft.arguments(__doc__, "state_map").parse_args()
    ft.check_outputs(args.out, args.force)
    rows = ft.read_table(args.table, [name for name, *_ in MAPS])
    panels = ft.curves(rows, ("attraction",), args.allow_mixed_n, what="state-map panel")
    strengths = sorted(a for (a,) in panels)
    rates = sorted({r["shear-rate"] for r in rows})
    phis = sorted({r["phi"] for r in rows})
    if rates[0] <= 0:
        raise ft.FigureError("a state map needs shear rates > 0 (a log axis)")
    x_edges, y_edges = edges(rates, True), edges(phis, False)
    annotate = len(rates) * len(phis) <= 48
    fig, axes = ft.grid(len(MAPS) * len(strengths), len(strengths), width=2.8, height=2.5,
                        sharex=True, sharey=True)
    for i, (name, label, cmap) in enumerate(MAPS):
        lo, hi = limits(name, [r[name] for r in rows])
        image = None
        for j, a in enumerate(strengths):
            ax = axes[i * len(strengths) + j]
            total = np.zeros((len(phis), len(rates)))
            count = np.zeros((len(phis), len(rates)))
            for r in panels[(a,)]:
                k, m = phis.index(r["phi"]), rates.index(r["shear-rate"])
                total[k, m] += r[name]
                count[k, m] += 1
            with np.errstate(invalid="ignore"):
                z = total / count
            ax.pcolormesh(x_edges, y_edges, np.ma.masked_where(count == 0, count),
                          cmap=matplotlib.colors.ListedColormap(["0.8"]), shading="flat")
            image = ax.pcolormesh(x_edges, y_edges, np.ma.masked_invalid(z), cmap=cmap,
                                  vmin=lo, vmax=hi, shading="flat", edgecolors="w",
                                  linewidth=0.5)
            if annotate:
                for k, phi in enumerate(phis):
                    for m, rate in enumerate(rates):
                        if count[k, m] and math.isfinite(z[k, m]):
                            r, g, b, _ = image.cmap(image.norm(z[k, m]))
                            ink = "w" if 0.299 * r + 0.587 * g + 0.114 * b < 0.5 else "k"
                            ax.text(rate, phi, f"{z[k, m]:.2f}", ha="center", va="center",
                                    fontsize=6, color=ink)
            ax.set_xscale("log")
            if len(phis) <= 8:
                ax.set_yticks(phis)
            if i == 0:
                ax.set_title(ft.attraction_label(a), fontsize=9)
            if i == len(MAPS) - 1:
                ax.set_xlabel(ft.RATE_LABEL)
            if j == 0:
                ax.set_ylabel(ft.PHI_LABEL)
        bar = fig.colorbar(image, ax=axes[i * len(strengths):(i + 1) * len(strengths)],
                           shrink=0.9)
        bar.set_label(label)
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("state_map.py", body))
