#!/usr/bin/env python3
"""Every C++ source of the project is formatted by the checked-in .clang-format.

Usage: check_format.py SOURCE_DIR [--clang-format PATH]
Prints one line per file that clang-format would change and exits 1; 0 when all are formatted.
"""
import argparse
import os
import shutil
import subprocess
import sys

FOLDERS = ["libdem", "libanalysis", "tools", "tests", "bench"]
SUFFIXES = (".cpp", ".hpp")


def sources(root):
    for folder in FOLDERS:
        for base, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if name.endswith(SUFFIXES):
                    yield os.path.join(base, name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source_dir")
    ap.add_argument("--clang-format", default="clang-format")
    args = ap.parse_args()
    tool = shutil.which(args.clang_format)
    if tool is None:
        print(f"{args.clang_format}: not found (scripts/install-deps.sh installs it)")
        return 1
    if not os.path.isfile(os.path.join(args.source_dir, ".clang-format")):
        print(f"{args.source_dir}: no .clang-format")
        return 1
    files = sorted(sources(args.source_dir))
    unformatted = []
    for path in files:
        # --dry-run -Werror: a non-zero exit and a diagnostic when the file would change.
        r = subprocess.run([tool, "--dry-run", "-Werror", "--style=file", path],
                           capture_output=True, text=True, cwd=args.source_dir)
        if r.returncode != 0:
            # The first diagnostic says where: "PATH:LINE:COLUMN: error: ...".
            first = next((line for line in r.stderr.splitlines() if ": error:" in line), "")
            where = first.split(": error:")[0].rsplit(":", 2)
            at = f":{where[1]}:{where[2]}" if len(where) == 3 else ""
            unformatted.append(path)
            print(f"{os.path.relpath(path, args.source_dir)}{at}: not formatted by .clang-format; "
                  f"run clang-format -i on it")
    version = subprocess.run([tool, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"{len(files) - len(unformatted)} of {len(files)} C++ files formatted ({version})")
    return 1 if unformatted or not files else 0


if __name__ == "__main__":
    sys.exit(main())
