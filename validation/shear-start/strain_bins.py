#!/usr/bin/python3
"""The shear-start comparison in strain bins of 2: for each run file given, dem-stats (sigma_xy,
Omega, z, C_tau: window means with their blocking errors), dem-dist (the median of
|omega_i|/(rate/2)) and dem-profile (the band widths w50 and w90 over ly, and the spread of
sigma_yx(y), which momentum balance makes uniform in steady shear) over strain 0:2, 2:4, ..., 8:10;
a markdown table on stdout.

Usage: strain_bins.py BUILD_TOOLS_DIR RUN.h5 [RUN.h5 ...]
"""
import json
import os
import subprocess
import sys

B = os.path.join(sys.argv[1], "")
def tool(*a):
    r = subprocess.run([B + a[0]] + list(a[1:]), capture_output=True, text=True)
    if r.returncode: print(r.stderr); return None
    return json.loads(r.stdout)[0]
print("| start | strain | sigma_xy | Omega | z | C_tau | median abs(omega)/(rate/2) | w50/ly | w90/ly | sigma_yx spread |")
print("|---|---|---|---|---|---|---|---|---|---|")
for f in sys.argv[2:]:
    start = "rest" if "rest" in f else "affine"
    for lo in (0, 2, 4, 6, 8):
        w = f"{lo}:{lo+2}"
        s = tool("dem-stats", f, "--window", w)
        d = tool("dem-dist", f, "--window", w)
        p = tool("dem-profile", f, "--window", w)
        if s is None or d is None or p is None: continue
        o = s["observables"]
        fmt = lambda k, n=3: f"{o[k]['mean']:.{n}g} ± {o[k]['error']:.1g}"
        loc = p["checks"]["localization"]
        print(f"| {start} | {w} | {fmt('shear_stress')} | {fmt('mean_spin_ratio')} | {fmt('coordination')} | {fmt('torque_sign_correlation')} | {d['spin_cdf']['median']:.3g} | {loc['w50_over_ly']:.2f} | {loc['w90_over_ly']:.2f} | {p['checks']['sigma_yx_uniformity']:.2f} |")
