#!/usr/bin/python3
"""workflow/scripts/validation.py (the `validation` rule) on made-up products whose answers are
known: a Bagnold exponent fitted from stresses that follow rate^2 exactly and rate^1.5 exactly,
flow curves that coincide, cohesive systems equal to and far from the dry ones, a collapsed and a
non-collapsed strain bin, the low-rate statements at two sizes (each verdict both ways), the splice into a markdown file between its markers (and the refusal of a
file without them), and an incomplete run refused.

Usage: check_validation_table.py SOURCE_DIR [--workdir DIR]
"""
import csv
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402

OBS = ["shear_stress", "shear_stress_attractive", "coordination", "torque_rms", "mean_spin_ratio",
       "torque_sign_correlation"]


def row(phi, a, rate, sigma, rel=0.01, z=2.0, tau=1e-3, omega=1.0, ctau=0.1, att=0.0, complete=1,
        n=8192):
    r = {"phi": phi, "attraction": a, "shear-rate": rate, "N": n,
         "file": f"runs/phi{phi:g}_a{a:g}_rate{rate:g}_N{n}_seed1.h5", "window_start": 1,
         "window_end": 5, "samples": 100, "complete": complete}
    for name, v in zip(OBS, [sigma, att, z, tau, omega, ctau]):
        r[name], r[f"{name}_error"], r[f"{name}_blocks"] = v, abs(v) * rel or 1e-12, 20
    return r


def write_table(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def main():
    t = setup(__doc__, "Validation table", build=False, source=True)
    script = os.path.join(t.source, "workflow", "scripts", "validation.py")
    rates = [5e-4, 1e-3, 2e-3, 5e-3]
    rows = [row(0.75, 0, g, 3.0 * g ** 2) for g in rates]
    rows += [row(0.77, 0, g, 5.0 * g ** 2) for g in rates]
    rows += [row(0.79, 0, g, 0.1 * g ** 1.5) for g in rates]
    # phi 0.81: the attractions within 0.5 % of the dry stress
    rows += [row(0.81, a, g, 1e-2 * (1 + 0.005 * (a > 0))) for a in (0, 1e-5, 1e-3) for g in (1e-3, 5e-3)]
    # phi 0.75, rate 5e-3: a = 1e-5 equal to dry; a = 1e-3 at z 3 against 2
    rows += [row(0.75, 1e-5, 5e-3, 3.0 * 5e-3 ** 2), row(0.75, 1e-3, 5e-3, 3.0 * 5e-3 ** 2, z=3.0, att=1e-5)]
    # and at rate 2e-3, a = 1e-3 at z 4 against 2: the difference shrinks from 100 % to 50 %
    rows += [row(0.75, 1e-3, 2e-3, 3.0 * 2e-3 ** 2, z=4.0, att=1e-6)]
    table = os.path.join(t.work, "table.csv")
    write_table(table, rows)
    bins = os.path.join(t.work, "bins.csv")
    with open(bins, "w", newline="") as f:
        w = csv.DictWriter(f, ["start", "strain", "sigma_xy", "sigma_xy_error", "Omega", "Omega_error",
                               "z", "z_error", "median_spin", "w90"])
        w.writeheader()
        w.writerow(dict(start="rest", strain="6:8", sigma_xy=3e-5, sigma_xy_error=1e-6, Omega=0.6,
                        Omega_error=0.01, z=2.1, z_error=0.01, median_spin=0.8, w90=0.12))
        w.writerow(dict(start="affine", strain="8:10", sigma_xy=5e-7, sigma_xy_error=1e-8, Omega=0.04,
                        Omega_error=0.01, z=2.0, z_error=0.01, median_spin=0.06, w90=0.9))
    profiles = os.path.join(t.work, "profiles")
    os.makedirs(profiles)
    for r in rows:
        name = os.path.splitext(os.path.basename(r["file"]))[0]
        w90 = 0.3 if r["phi"] == 0.81 and r["attraction"] == 1e-3 and r["shear-rate"] == 1e-3 else 0.9
        with open(os.path.join(profiles, name + ".json"), "w") as f:
            json.dump([{"checks": {"localization": {"w90_over_ly": w90}}}], f)
    # The low-rate sweep (two sizes): at rate 1e-4 every statement holds (the plateau within 10 %);
    # at 5e-5 the cohesive C_tau of N = 2048 is positive, a = 1e-5 at phi 0.805 stays on the dry
    # branch, the attractive share is 0.05, the plateau 11 % low.
    low = []
    for n in (1024, 2048):
        low += [row(0.75, 0, 1e-4, 1e-6, z=0.2, ctau=0.05, n=n),
                row(0.75, 1e-3, 1e-4, 5.8e-5, z=2.4, ctau=-0.05, att=0.21 * 5.8e-5, n=n),
                row(0.75, 0, 5e-5, 3e-7, z=0.2, ctau=0.05, n=n),
                row(0.75, 1e-3, 5e-5, 5e-5, z=2.4, ctau=0.02 if n == 2048 else -0.05,
                    att=0.05 * 5e-5, n=n),
                row(0.805, 0, 1e-4, 1e-4, z=1.6, n=n), row(0.805, 1e-5, 1e-4, 3e-4, z=3.1, n=n),
                row(0.805, 0, 5e-5, 1e-4, z=1.6, n=n), row(0.805, 1e-5, 5e-5, 1.02e-4, z=1.62, n=n)]
    lowtable = os.path.join(t.work, "lowrate.csv")
    write_table(lowtable, low)
    lowprofiles = os.path.join(t.work, "lowprofiles")
    os.makedirs(lowprofiles)
    for r in low:  # one banded low-rate run: phi 0.75, a = 1e-3, rate 5e-5, N = 2048
        name = os.path.splitext(os.path.basename(r["file"]))[0]
        w90 = 0.4 if name == "phi0.75_a0.001_rate5e-05_N2048_seed1" else 0.88
        with open(os.path.join(lowprofiles, name + ".json"), "w") as f:
            json.dump([{"checks": {"localization": {"w90_over_ly": w90}}}], f)
    doc = os.path.join(t.work, "doc.md")
    with open(doc, "w") as f:
        f.write("# before\n\n<!-- BEGIN reproduction -->\nold\n<!-- END reproduction -->\n\nafter\n")
    out = os.path.join(t.work, "section.md")
    r = subprocess.run(["/usr/bin/python3", script, "--table", table, "--profiles", profiles,
                        "--collapse", bins, "--lowrate", lowtable, "--lowrate-profiles", lowprofiles, "--out", out, "--splice", doc],
                       capture_output=True, text=True)
    t.check.require(r.returncode == 0, "validation.py runs on the made-up products", r.stderr)
    text = open(out).read()
    lines = {l.split("|")[1].strip(): l for l in text.splitlines() if l.startswith("| ")}

    def cell(statement, k):
        return lines[statement].split("|")[k].strip() if statement in lines else ""

    for phi, expo in ((0.75, "2.000"), (0.77, "2.000")):
        t.check(cell(f"Bagnold exponent, dry, phi = {phi:g}", 3).startswith(expo + " ± ")
                and cell(f"Bagnold exponent, dry, phi = {phi:g}", 4).startswith("agrees"),
                f"sigma = c rate^2 at phi {phi}: exponent {expo}, agrees "
                f"({cell(f'Bagnold exponent, dry, phi = {phi:g}', 3)[:20]})")
    t.check(cell("Bagnold exponent, dry, phi = 0.79", 3).startswith("1.500 ± ")
            and cell("Bagnold exponent, dry, phi = 0.79", 4).startswith("differs: -0.50"),
            "sigma = c rate^1.5 at phi 0.79: exponent 1.500, differs by -0.50")
    c = cell("flow curves coincide, phi = 0.81, rate 0.001", 4)
    t.check(c.startswith("coincide") and "0.5 %" in c, f"phi 0.81: coincide within 0.5 % ({c})")
    conv = cell("high rates: a = 1e-05 against dry, phi = 0.75, rate 0.005", 4)
    far = cell("high rates: a = 0.001 against dry, phi = 0.75, rate 0.005", 4)
    t.check(conv.startswith("converged: within 10 % of dry") and far.startswith("not converged: largest difference z +50 %")
            and "z 3 ± 0.03 (dry 2 ± 0.02, +50 %)" in lines.get(
                "high rates: a = 0.001 against dry, phi = 0.75, rate 0.005", ""),
            f"high rates: a = 1e-5 converged, a = 1e-3 (z +50 %) not ({conv[:30]}; {far[:40]})")
    tr = cell("high rates: a = 0.001, the largest difference from dry against the rate", 3)
    t.check(tr == "100 % at 0.002 → 50 % at 0.005" and cell(
        "high rates: a = 0.001, the largest difference from dry against the rate", 4) == "converging",
        f"the trend of a = 1e-3 over the rates: 100 % → 50 %, converging ({tr})")
    t.check("local exponents between neighbouring rates 1.50, 1.50, 1.50" in lines.get(
        "Bagnold exponent, dry, phi = 0.79", ""), "the local exponents between neighbouring rates")
    t.check(cell("attractive part of sigma_xy, a = 1e-3, phi = 0.75, rate 0.005", 3).endswith(
        f"{1e-5 / (3 * 5e-3 ** 2):.3g} ± 0.002"), "the attractive share (0.133, relative errors 1 % and 1 %) of sigma_xy with its error")
    rest = cell("collapse, phi = 0.75, a = 1e-3, rate 2e-4, start rest, strain 6:8", 4)
    aff = cell("collapse, phi = 0.75, a = 1e-3, rate 2e-4, start affine, strain 8:10", 4)
    t.check(rest.startswith("no collapse by strain 8: Omega 12 times") and aff == "collapsed",
            f"the collapse bins: Omega 0.6 is no collapse, Omega 0.04 at 1e-2 of the plateau is ({rest[:40]})")
    loc = [l for s, l in lines.items() if s.startswith("localisation of the sweep")]
    t.check(len(loc) == 1 and "banded: phi0.81_a0.001_rate0.001_N8192_seed1 (0.30)" in loc[0],
            "the one banded run is named")
    loc = [l for s, l in lines.items() if s.startswith("localisation of the low-rate runs")]
    t.check(len(loc) == 1 and "0.40 to 0.88 over 16 runs" in loc[0]
            and "banded: phi0.75_a0.001_rate5e-05_N2048_seed1 (0.40)" in loc[0],
            "the low-rate runs' band widths, the banded one named")
    z4 = cell("low rates: z dry far below a = 1e-3, phi = 0.75, rate 0.0001", 4)
    t.check(z4 == "far below: the dry z is at most 0.08 of the cohesive one (paper 0.08)" and
            "N = 1024: dry 0.2 ± 0.002, a = 1e-3 2.4 ± 0.02 (ratio 0.08" in lines.get(
                "low rates: z dry far below a = 1e-3, phi = 0.75, rate 0.0001", "") and "N = 2048" in z4 + cell(
                "low rates: z dry far below a = 1e-3, phi = 0.75, rate 0.0001", 3),
            f"low rates: z 0.2 against 2.4 at both sizes is far below ({z4})")
    c4 = cell("low rates: C_tau > 0 dry, < 0 at a = 1e-3, phi = 0.75, rate 0.0001", 4)
    c5 = cell("low rates: C_tau > 0 dry, < 0 at a = 1e-3, phi = 0.75, rate 5e-05", 4)
    t.check(c4.startswith("agrees") and c5 == "differs: signs (dry, cohesive; 0 within 2 errors) "
            "N = 1024 (+, -), N = 2048 (+, +)", f"low rates: the C_tau signs, and the size that differs named ({c5})")
    b4 = cell("low rates: the weakest attraction selects the high-stress branch, phi = 0.805, rate 0.0001", 4)
    b5 = cell("low rates: the weakest attraction selects the high-stress branch, phi = 0.805, rate 5e-05", 4)
    t.check(b4.startswith("agrees") and b5.startswith("differs: both on one branch"),
            f"low rates: phi 0.805, z x1.9 and sigma x3 is the high-stress branch, x1.01 one branch ({b5[:30]})")
    s4 = cell("low rates: attractive part of sigma_xy, a = 1e-3, phi = 0.75, rate 0.0001", 4)
    s5 = cell("low rates: attractive part of sigma_xy, a = 1e-3, phi = 0.75, rate 5e-05", 4)
    t.check(s4.startswith("agrees") and s5.startswith("differs: 0.05, 0.05 against 0.21"),
            f"low rates: an attractive share of 0.21 agrees, 0.05 differs ({s5[:40]})")
    p4 = cell("low rates: the yield-stress plateau of sigma_xy, a = 1e-3, phi = 0.75, rate 0.0001", 4)
    p5 = cell("low rates: the yield-stress plateau of sigma_xy, a = 1e-3, phi = 0.75, rate 5e-05", 4)
    t.check(p4 == "agrees within 10 % at every N (5.8e-05, 5.8e-05 against 5.6e-05)"
            and p5.startswith("differs: 5e-05, 5e-05 against 5.6e-05"),
            f"low rates: the plateau 5.8e-5 (4 %, 3.4 errors) is within 10 %, 5e-5 (11 %) differs ({p4}; {p5[:40]})")
    t.check("low-rate sweep's 16 runs (N = 1024, 2048 side by side" in text,
            "the section says how many low-rate runs of which sizes")
    spliced = open(doc).read()
    t.check(spliced.startswith("# before\n\n<!-- BEGIN reproduction -->") and spliced.endswith(
        "<!-- END reproduction -->\n\nafter\n") and "\nold\n" not in spliced and text.strip() in spliced,
        "the section replaces the old one between the markers; the rest of the file is kept")
    plain = os.path.join(t.work, "plain.md")
    with open(plain, "w") as f:
        f.write("no markers\n")
    r = subprocess.run(["/usr/bin/python3", script, "--table", table, "--out", out, "--splice", plain],
                       capture_output=True, text=True)
    t.check(r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1 and "plain.md" in r.stderr
            and open(plain).read() == "no markers\n" and open(out).read() == text,
            f"a file without the markers: one line naming it, exit 1, it and --out unchanged ({r.stderr.strip()})")
    rows[0]["complete"] = 0
    write_table(table, rows)
    r = subprocess.run(["/usr/bin/python3", script, "--table", table, "--out", out],
                       capture_output=True, text=True)
    t.check(r.returncode == 1 and "not complete" in r.stderr and "phi0.75_a0_rate0.0005" in r.stderr,
            f"an incomplete run refused, named ({r.stderr.strip()})")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
