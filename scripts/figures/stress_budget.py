#!/usr/bin/env python3
"""Shear-stress budget: the total shear stress sigma_xy (black circles), its repulsive part
sigma_xy^rep (blue squares: the elastic repulsion of overlapping pairs) and its attractive part
sigma_xy^att (orange diamonds: the attractive shell) against the shear rate, log-log; rows are
packing fractions, columns attraction strengths. As in the paper, negative values are drawn by
their magnitude with open symbols; a part that is zero (no attraction) is not drawn. The total
also holds the tangential, dissipative and kinetic parts (the table's other shear_stress_*
columns).

Usage: stress_budget.py TABLE.csv [--out BASE] [--force] [--allow-mixed-N]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402

PARTS = (("shear_stress", r"$\sigma_{xy}$", "k", "o"),
         ("shear_stress_repulsive", r"$\sigma_{xy}^{\rm rep}$", "tab:blue", "s"),
         ("shear_stress_attractive", r"$\sigma_{xy}^{\rm att}$", "tab:orange", "D"))


def body():
    args = ft.arguments(__doc__, "stress_budget").parse_args()
    ft.check_outputs(args.out, args.force)
    columns = [c for name, *_ in PARTS for c in (name, name + "_error")]
    rows = ft.read_table(args.table, columns)
    by_curve = ft.curves(rows, ("phi", "attraction"), args.allow_mixed_n)
    phis = sorted({p for p, _ in by_curve})
    strengths = sorted({a for _, a in by_curve})
    fig, axes = ft.grid(len(phis) * len(strengths), len(strengths))
    for k, ((phi, a), members) in enumerate(
            (key, by_curve.get(key)) for key in [(p, a) for p in phis for a in strengths]):
        ax = axes[k]
        ax.set_title(rf"$\varphi = {phi:g}$, " + ft.attraction_label(a), fontsize=9)
        if not members:
            ax.text(0.5, 0.5, "no runs", transform=ax.transAxes, ha="center", va="center")
            continue
        for name, label, colour, marker in PARTS:
            x, y = ft.values(members, name)
            ft.plot_signed(ax, x, y, ft.errors(members, name), colour, marker, label)
        ft.log_axes(ax, "xy")
        ax.set_xlabel(ft.RATE_LABEL)
        ax.set_ylabel(r"stress [$k_n$]")
    # One legend for all panels, above them (inside, it would cover points).
    handles = max((ax.get_legend_handles_labels() for ax in axes), key=lambda h: len(h[0]))
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.legend(*handles, loc="upper center", ncol=3, fontsize=8, frameon=False,
               title="open symbols: negative values, by magnitude", title_fontsize=8)
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("stress_budget.py", body))
