#!/usr/bin/env python3
"""Rate response of the contact and rotational statistics: the coordination number z, the torque
amplitude tau_rms (log scale), the normalised mean spin Omega = <omega_i>/(-rate/2) and the
torque-sign correlation C_tau between contacting particles, against the shear rate (log); rows
are the four quantities, columns the packing fractions, one curve per attraction strength (the
paper's symbols). Dotted lines mark Omega = 1 (affine rotation), Omega = 0 and C_tau = 0.

Usage: rate_response.py TABLE.csv [--out BASE] [--force] [--allow-mixed-N]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figtable as ft  # noqa: E402

QUANTITIES = (("coordination", r"coordination $z$", False, ()),
              ("torque_rms", r"$\tau_{\rm rms}$ [$k_n d_0^2$]", True, ()),
              ("mean_spin_ratio", r"mean spin $\Omega$", False, (0.0, 1.0)),
              ("torque_sign_correlation", r"$C_\tau$", False, (0.0,)))


def body():
    args = ft.arguments(__doc__, "rate_response").parse_args()
    ft.check_outputs(args.out, args.force)
    rows = ft.read_table(args.table, [c for q, *_ in QUANTITIES for c in (q, q + "_error")])
    by_curve = ft.curves(rows, ("phi", "attraction"), args.allow_mixed_n)
    phis = sorted({p for p, _ in by_curve})
    fig, axes = ft.grid(len(QUANTITIES) * len(phis), len(phis), width=3.0, height=2.2,
                        sharex=True)
    seen = {}
    for i, (name, label, log_y, guides) in enumerate(QUANTITIES):
        for j, phi in enumerate(phis):
            ax = axes[i * len(phis) + j]
            for (p, a), members in by_curve.items():
                if p != phi:
                    continue
                colour, marker = ft.style(a, seen)
                x, y = ft.values(members, name)
                if log_y:
                    ft.plot_signed(ax, x, y, ft.errors(members, name), colour, marker,
                                   ft.attraction_label(a), size=4)
                else:
                    ax.errorbar(x, y, yerr=ft.errors(members, name), color=colour,
                                marker=marker, ms=4, lw=0.8, capsize=2,
                                label=ft.attraction_label(a))
            for g in guides:
                ax.axhline(g, color="0.5", ls=":", lw=0.8)
            ft.log_axes(ax, "xy" if log_y else "x")
            if i == 0:
                ax.set_title(rf"$\varphi = {phi:g}$")
            if i == len(QUANTITIES) - 1:
                ax.set_xlabel(ft.RATE_LABEL)
            if j == 0:
                ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    ft.save(fig, args.out, args.force, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(ft.main("rate_response.py", body))
