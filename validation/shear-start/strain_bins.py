#!/usr/bin/python3
"""The shear-start comparison in strain bins. For each run file given and each bin (default 0:2,
2:4, ..., 8:10): dem-stats (sigma_xy and its parts, Omega, z, C_tau: window means with their
blocking errors), dem-dist (the median of |omega_i|/(rate/2) pooled over the bin's frames; its
error: half the difference of the two half-bins' medians) and dem-profile (the band widths w50
and w90 over ly, and the spread of sigma_yx(y), which momentum balance makes uniform in steady
shear). Markdown tables on stdout; --csv writes the same numbers for the workflow's `validation`
rule. A run's start (rest or affine) is read from its file name.

Usage: strain_bins.py BUILD_TOOLS_DIR RUN.h5 [RUN.h5 ...] [--bins 5.5:6,6:8,8:10] [--csv OUT.csv]
"""
import argparse
import csv
import json
import os
import subprocess
import sys

PARTS = ["repulsive", "attractive", "tangential", "dissipative", "kinetic"]
COLUMNS = (["start", "strain", "sigma_xy", "sigma_xy_error", "Omega", "Omega_error", "z", "z_error",
            "C_tau", "C_tau_error", "blocks", "median_spin", "median_spin_error", "w50", "w90", "sigma_yx_spread"]
           + [f"sigma_{p}{e}" for p in PARTS for e in ("", "_error")] + ["file"])


def tool(bin_dir, *args):
    r = subprocess.run([os.path.join(bin_dir, args[0])] + list(args[1:]), capture_output=True,
                       text=True)
    if r.returncode:
        sys.exit(f"strain_bins.py: {' '.join(args)}: {r.stderr.strip()}")
    return json.loads(r.stdout)[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("bin")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--bins", default="0:2,2:4,4:6,6:8,8:10")
    ap.add_argument("--csv")
    a = ap.parse_args()
    rows = []
    for f in a.runs:
        start = "rest" if "rest" in os.path.basename(f) else "affine"
        for w in a.bins.split(","):
            s = tool(a.bin, "dem-stats", f, "--window", w)
            d = tool(a.bin, "dem-dist", f, "--window", w)
            p = tool(a.bin, "dem-profile", f, "--window", w)
            o = s["observables"]
            # The median's error: half the difference of the bin halves' medians (two blocks).
            lo, hi = (float(x) for x in w.split(":"))
            halves = [tool(a.bin, "dem-dist", f, "--window", f"{u:g}:{v:g}")["spin_cdf"]["median"]
                      for u, v in ((lo, 0.5 * (lo + hi)), (0.5 * (lo + hi), hi))]
            loc = p["checks"]["localization"]
            rows.append({
                "start": start, "strain": w,
                "sigma_xy": o["shear_stress"]["mean"], "sigma_xy_error": o["shear_stress"]["error"],
                "Omega": o["mean_spin_ratio"]["mean"], "Omega_error": o["mean_spin_ratio"]["error"],
                "z": o["coordination"]["mean"], "z_error": o["coordination"]["error"],
                "C_tau": o["torque_sign_correlation"]["mean"],
                "C_tau_error": o["torque_sign_correlation"]["error"],
                "blocks": o["shear_stress"]["blocks"], "median_spin": d["spin_cdf"]["median"],
                "median_spin_error": 0.5 * abs(halves[1] - halves[0]),
                "w50": loc["w50_over_ly"], "w90": loc["w90_over_ly"],
                "sigma_yx_spread": p["checks"]["sigma_yx_uniformity"], "file": os.path.basename(f)})
            for part in PARTS:
                rows[-1][f"sigma_{part}"] = o[f"shear_stress_{part}"]["mean"]
                rows[-1][f"sigma_{part}_error"] = o[f"shear_stress_{part}"]["error"]
    print("| start | strain | sigma_xy [kn] | Omega | z | C_tau | median abs(omega)/(rate/2) | "
          "w50/ly | w90/ly | sigma_yx spread |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        pm = lambda k: f"{r[k]:.3g} ± {r[k + '_error']:.1g}"
        print(f"| {r['start']} | {r['strain']} | {pm('sigma_xy')} | {pm('Omega')} | {pm('z')} | "
              f"{pm('C_tau')} | {r['median_spin']:.3g} ± {r['median_spin_error']:.1g} | {r['w50']:.2f} | {r['w90']:.2f} | "
              f"{r['sigma_yx_spread']:.2f} |")
    print()
    print("| start | strain | " + " | ".join(f"sigma_xy {p}" for p in PARTS) + " |")
    print("|---|---|" + "---|" * len(PARTS))
    for r in rows:
        cells = [f"{r[f'sigma_{p}']:.3g} ± {r[f'sigma_{p}_error']:.1g}" for p in PARTS]
        print(f"| {r['start']} | {r['strain']} | " + " | ".join(cells) + " |")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, COLUMNS)
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
