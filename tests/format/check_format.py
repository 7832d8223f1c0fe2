#!/usr/bin/env python3
"""Every C++ source of the project is formatted by the checked-in .clang-format.

Usage: check_format.py SOURCE_DIR [--clang-format PATH]
Prints one line per file that clang-format would change and exits 1; 0 when all are formatted.
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import setup  # noqa: E402

FOLDERS = ["libdem", "libanalysis", "tools", "tests", "bench"]
SUFFIXES = (".cpp", ".hpp")


def sources(root):
    for folder in FOLDERS:
        for base, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if name.endswith(SUFFIXES):
                    yield os.path.join(base, name)


def main():
    t = setup(__doc__, "source format",
              lambda ap: ap.add_argument("--clang-format", default="clang-format", help="the formatter to run"),
              build=False, source=True, workdir=False)
    args, source, check = t.args, t.source, t.check
    tool = shutil.which(args.clang_format)
    check.require(tool is not None, f"{args.clang_format} is installed (scripts/install-deps.sh installs it)")
    check.require(os.path.isfile(os.path.join(source, ".clang-format")), f"{source} has a .clang-format")
    files = sorted(sources(source))
    unformatted = []
    for path in files:
        # --dry-run -Werror: a non-zero exit and a diagnostic when the file would change.
        r = subprocess.run([tool, "--dry-run", "-Werror", "--style=file", path],
                           capture_output=True, text=True, cwd=source)
        if r.returncode != 0:
            # The first diagnostic says where: "PATH:LINE:COLUMN: error: ...".
            first = next((line for line in r.stderr.splitlines() if ": error:" in line), "")
            where = first.split(": error:")[0].rsplit(":", 2)
            at = f":{where[1]}:{where[2]}" if len(where) == 3 else ""
            unformatted.append(path)
            check.fail(f"{os.path.relpath(path, source)}{at}: not formatted by .clang-format; "
                       f"run clang-format -i on it")
    version = subprocess.run([tool, "--version"], capture_output=True, text=True).stdout.strip()
    check(files and not unformatted,
          f"{len(files) - len(unformatted)} of {len(files)} C++ files formatted ({version})")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
