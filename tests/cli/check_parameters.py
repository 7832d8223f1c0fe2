#!/usr/bin/env python3
"""The one parameter table, as a user meets it.

* `dem-sim --help` shows every key of the table with its default as written ("0.80", not
  0.80000000000000004) and its unit.
* The README's key table is `dem-sim --keys`, byte for byte.
* The keys are written in one place: no C++ source but the table's names a key in a string
  literal, except the uses listed in ALLOWED (each with its reason).
* A scene file that sets every stored key is read, and what it set is what the run file stores.

Usage: check_parameters.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import os
import re
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

TABLE = "libdem/core/run_parameters.cpp"
# A key's name as a string literal outside the table, and why that is not a second definition.
ALLOWED = {
    ("strain", "libdem/core/observables.cpp"): "the observable 'strain' (a series name)",
    ("strain", "libdem/core/observables.hpp"): "kStrainSeries, that series' name",
    ("strain", "libdem/format/layout.hpp"): "the checkpoint dataset /checkpoints/strain",
    ("strain", "libdem/format/run_file_writer.cpp"): "the checkpoint dataset /checkpoints/strain",
    ("strain", "libdem/format/run_file_reader.cpp"): "the checkpoint dataset /checkpoints/strain",
    ("threads", "libdem/format/run_file_writer.cpp"): "the schema's attribute /parameters@threads",
    ("out", "tools/dem-sim/main.cpp"): "whether --out was given (a branch goes to a new file)",
    ("out", "tools/dem-export/main.cpp"): "dem-export's own --out option",
    ("out", "tools/common/run_file_tool.cpp"): "the analysis tools' own --out option",
    ("mu", "tools/dem-dist/main.cpp"): "the output field mu (the friction coefficient the run used)",
    ("phi", "tools/dem-profile/main.cpp"): "the output field phi(y), the local packing fraction",
    ("phi", "tools/dem-collect/main.cpp"): "the table's row key, the columns the figure scripts group runs by",
    ("attraction", "tools/dem-collect/main.cpp"): "the table's row key, the columns the figure scripts group runs by",
    ("shear-rate", "tools/dem-collect/main.cpp"): "the table's row key, the columns the figure scripts group runs by",
    ("N", "tools/dem-collect/main.cpp"): "the table's row key, the columns the figure scripts group runs by",
    ("seed", "tools/dem-collect/main.cpp"): "keys in which the runs of one model may differ (replicas, placements)",
    ("from-lammps", "tools/dem-collect/main.cpp"): "keys in which the runs of one model may differ (replicas, placements)",
    ("out", "tools/dem-collect/main.cpp"): "dem-collect's own --out option",
    ("out", "tools/dem-render/main.cpp"): "dem-render's own --out option (and --info's field out)",
    ("kn", "tools/dem-render/render.cpp"): "the unit kn of a colour bar's divisor (p_rms, tau_rms)",
}


def table_rows(markdown):
    """(key, default, unit, meaning) of each row of `dem-sim --keys`."""
    rows = []
    for line in markdown.splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows.append((cells[0].strip("`"), cells[1].strip("`") if cells[1] != "(none)" else "",
                     cells[2], cells[3]))
    return rows


def main():
    t = setup(__doc__, "parameter table", source=True)
    sim, source, check = t.sim, t.source, t.check

    keys = run([sim, "--keys"])
    check(keys.returncode == 0 and keys.stdout.startswith("| key | default | unit | meaning |"),
          "dem-sim --keys prints the key table")
    rows = table_rows(keys.stdout)
    check(len(rows) >= 29, f"the table has a row per key ({len(rows)} rows)")

    helptext = run([sim, "--help"]).stdout
    flat = " ".join(helptext.split())  # Boost wraps long lines
    # Boost shows no "(=)" for an empty default (from-lammps).
    shown = {k: (rf"--{re.escape(k)} (NUMBER|TEXT) \(={re.escape(d)}\)" if d else
                 rf"--{re.escape(k)} TEXT ") for k, d, u, m in rows}
    missing = [k for k, pattern in shown.items() if not re.search(pattern, helptext)]
    check(not missing, f"--help lists every key with its default as written (missing: {missing})")
    no_unit = [k for k, d, u, m in rows if f"[{u}]" not in flat]
    check(not no_unit, f"--help gives every key's unit (missing: {no_unit})")
    check("(=0.80)" in helptext and "0.80000000000000004" not in helptext,
          "--help shows phi's default as written, 0.80")

    readme = open(os.path.join(source, "README.md")).read()
    block = re.search(r"<!-- keys:[^\n]*-->\n(.*?)<!-- end of keys -->", readme, re.S)
    check(block is not None and block.group(1) == keys.stdout,
          "the README's key table is `dem-sim --keys`, byte for byte")

    names = [k for k, d, u, m in rows]
    strays = []
    for folder in ("libdem", "libanalysis", "tools"):
        for root, _, files in os.walk(os.path.join(source, folder)):
            for f in files:
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(root, f)
                rel = os.path.relpath(path, source)
                if rel == TABLE:
                    continue
                text = open(path).read()
                for k in names:
                    if f'"{k}"' in text and (k, rel) not in ALLOWED:
                        strays.append(f"{k} in {rel}")
    check(not strays, f"no key is named outside the table but where allowed (found: {strays})")

    # A scene file that sets every stored key (to its default, as written) is read whole.
    stored = [r for r in rows if r[0] not in ("threads", "out")]
    with open("every-key.cfg", "w") as f:
        for k, d, u, m in stored:
            if k == "from-lammps":
                continue
            value = {"N": "64", "phi": "0.8", "relax-ke": "1e-5", "steps": "20",
                     "sample-interval": "10", "attraction": "1e-3"}.get(k, d)
            f.write(f"{k} = {value}  # {m[:30]}\n")
    r = run([sim, "every-key.cfg", "--out", "every-key.h5", "-q"])
    check(r.returncode == 0, f"a scene file setting every stored key runs: {r.stderr.strip()[:200]}")
    if r.returncode == 0:
        with h5py.File("every-key.h5", "r") as f:
            attrs = f["parameters"].attrs
            check(float(attrs["attraction"]) == 1e-3 and int(attrs["N"]) == 64
                  and float(attrs["phi"]) == 0.8 and float(attrs["dt"]) == 2.5e-3,
                  "what the scene file set is what the run file stores")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
