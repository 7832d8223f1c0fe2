#!/usr/bin/env python3
"""Flow curves: the shear stress sigma_xy against the shear rate, log-log, one panel per packing
fraction phi, one curve per attraction strength (the paper's symbols: f_c = 0 black circles,
1e-5 blue squares, 1e-4 red triangles, 1e-3 magenta diamonds), with the standard errors of
dem-collect as error bars. A negative mean is drawn by its magnitude with an open symbol.

Usage: flow_curves.py TABLE.csv [--out BASE] [--force] [--allow-mixed-N]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402


def body():
    args = ft.arguments(__doc__, "flow_curves").parse_args()
    ft.check_outputs(args.out, args.force)
    rows = ft.read_table(args.table, ["shear_stress", "shear_stress_error"])
    by_curve = ft.curves(rows, ("phi", "attraction"), args.allow_mixed_n)
    phis = sorted({phi for phi, _ in by_curve})
    fig, axes = ft.grid(len(phis), 3)
    seen = {}
    for ax, phi in zip(axes, phis):
        for (p, a), members in by_curve.items():
            if p != phi:
                continue
            colour, marker = ft.style(a, seen)
            x, y = ft.values(members, "shear_stress")
            ft.plot_signed(ax, x, y, ft.errors(members, "shear_stress"), colour, marker,
                           ft.attraction_label(a))
        ft.log_axes(ax, "xy")
        ax.set_title(rf"$\varphi = {phi:g}$")
        ax.set_xlabel(ft.RATE_LABEL)
        ax.set_ylabel(ft.STRESS_LABEL)
        ax.legend(fontsize=7)
    fig.tight_layout()
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("flow_curves.py", body))
