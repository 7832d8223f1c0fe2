#!/usr/bin/env python3
"""The layers hold: dependencies point downwards only, and the format stands alone.

* Includes: each folder includes only its own layer and the layers below it (LAYERS); no two
  folders include each other, directly or round a circle.
* A build with -DDEM_ENGINE=OFF (core, format, analysis and the file tools; no engine source, no
  OpenMP, no -march=native) configures and builds; its dem-export and dem-log read every frozen
  sample and give the same output as the full build's; they link no OpenMP runtime.

Usage: check_layers.py BUILD_DIR SOURCE_DIR [--workdir DIR] [--no-build]
"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402

# What each part of the tree may include (by the included file's folder prefix).
CORE, FORMAT, ENGINE, PROTOCOL = "libdem/core", "libdem/format", "libdem/engine", "libdem/protocol"
ANALYSIS = "libanalysis"
LAYERS = {
    CORE: [CORE],
    FORMAT: [CORE, FORMAT],
    ENGINE: [CORE, ENGINE],
    PROTOCOL: [CORE, FORMAT, ENGINE, PROTOCOL],
    ANALYSIS: [CORE, FORMAT, ANALYSIS],
    "tools/dem-export": [CORE, FORMAT, ANALYSIS],
    "tools/dem-log": [CORE, FORMAT],
    "tools/dem-stats": [CORE, FORMAT, ANALYSIS],
    "tools/dem-dist": [CORE, FORMAT, ANALYSIS],
    "tools/dem-profile": [CORE, FORMAT, ANALYSIS],
    "tools/dem-corr": [CORE, FORMAT, ANALYSIS],
    "tools/dem-collect": [CORE, FORMAT, ANALYSIS],
    "tools/dem-render": [CORE, FORMAT],  # the drawing (cairo) and the program: no analysis, no engine
    "tools/dem-sim": [CORE, FORMAT, ENGINE, PROTOCOL, ANALYSIS],  # the one program of every layer
    "tools/common": [CORE, FORMAT],  # the front end, and the file tools' opening of run files
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:libdem|libanalysis)/[^"]+)"', re.M)


def sources(root, top):
    for d, _, files in os.walk(os.path.join(root, top)):
        for f in files:
            if f.endswith((".cpp", ".hpp", ".h")):
                yield os.path.relpath(os.path.join(d, f), root)


def part_of(path):
    return next((p for p in sorted(LAYERS, key=len, reverse=True) if path.startswith(p + "/")), None)


def cycles(edges):
    """Folder cycles (Tarjan's strongly connected components of more than one folder)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(set(edges) | {w for ws in edges.values() for w in ws}):
        if v not in index:
            visit(v)
    return found


def main():
    t = setup(__doc__, "layers", source=True, arguments=lambda ap: ap.add_argument(
        "--no-build", action="store_true", help="the include rules only"))
    source, build, work, check, args = t.source, t.build, t.work, t.check, t.args

    upward, edges = [], {}
    for top in ("libdem", "libanalysis", "tools"):
        for path in sources(source, top):
            text = open(os.path.join(source, path), errors="replace").read()
            here = part_of(path)
            for inc in INCLUDE.findall(text):
                a, b = os.path.dirname(path), os.path.dirname(inc)
                if a != b and not b.startswith(a + "/") and not a.startswith(b + "/"):
                    edges.setdefault(a, set()).add(b)
                if here and not any(inc.startswith(p + "/") for p in LAYERS[here]):
                    upward.append(f"{path} -> {inc}")
    check(not upward, f"no file includes a layer above its own (found: {upward[:5]})")
    unlisted = sorted({os.path.dirname(p) for top in ("libdem", "libanalysis", "tools")
                       for p in sources(source, top) if part_of(p) is None})
    check(not unlisted, f"every folder of sources has its layer rules (unlisted: {unlisted})")
    found = cycles(edges)
    check(not found, f"no folders include each other (cycles: {found})")
    if args.no_build:
        return t.finish()

    # The format alone: configure and build without the engine.
    alone = os.path.join(work, "format-only")
    cfg = run(["cmake", "-S", source, "-B", alone, "-DCMAKE_BUILD_TYPE=Release", "-DDEM_ENGINE=OFF",
               "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"])
    check(cfg.returncode == 0, f"a build without the engine configures {cfg.stderr.strip()[:300]}")
    b = run(["cmake", "--build", alone, "-j2"], timeout=1200)
    check(b.returncode == 0, f"... and builds {b.stdout[-300:] if b.returncode else ''}")
    commands = json.load(open(os.path.join(alone, "compile_commands.json")))
    compiled = [os.path.relpath(c["file"], source) for c in commands]
    engine = [f for f in compiled if f.startswith((ENGINE, PROTOCOL, "tools/dem-sim", "bench"))]
    check(compiled and not engine, f"it compiles no engine, protocol or dem-sim source ({engine[:3]})")
    flags = [c["file"] for c in commands if "-march=native" in c["command"] or "openmp" in c["command"]]
    check(not flags, f"nothing in it is compiled with -march=native or OpenMP ({flags[:3]})")
    for tool in ("dem-export", "dem-log", "dem-stats", "dem-dist", "dem-profile", "dem-corr", "dem-collect",
                 "dem-render"):
        exe = os.path.join(alone, "tools", tool)
        ldd = run(["ldd", exe])
        check(os.path.exists(exe) and "gomp" not in ldd.stdout, f"its {tool} links no OpenMP runtime")
    for minor in range(4):
        sample = os.path.join(source, "tests", "data", f"run-schema-1.{minor}.h5")
        for tool, extra in (("dem-export", ["--format", "csv"]), ("dem-log", ["--json"])):
            mine = run([os.path.join(alone, "tools", tool), sample] + extra)
            full = run([os.path.join(build, "tools", tool), sample] + extra)
            check(mine.returncode == 0 and mine.stdout == full.stdout and mine.stdout,
                  f"{tool} without the engine reads the 1.{minor} sample as the full build does")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
