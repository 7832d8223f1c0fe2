"""What the script tests share: their start (BUILD_DIR and --workdir parsed, a fresh working
directory to run in, the tools' paths), named checks that each pass or fail (all are run, the
failures are counted, and the last line reads "NAME: N passed, M failed"), the tools run with a
time limit, and file digests.

A script test reads

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
    from checklist import setup

    def main():
        t = setup(__doc__, "CLI checks")     # BUILD_DIR [--workdir DIR], now in the workdir
        t.check(run([t.sim, "--help"]).returncode == 0, "dem-sim --help")
        return t.finish()                    # the exit status: 1 if any check failed

    if __name__ == "__main__":
        sys.exit(main())
"""
import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile


class Checklist:
    """check(condition, what) prints "ok" or "FAIL" with `what` and remembers the failures."""

    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failures = []

    def __call__(self, condition, what):
        print(("ok   " if condition else "FAIL ") + what, flush=True)
        if condition:
            self.passed += 1
        else:
            self.failures.append(what)
        return bool(condition)

    def fail(self, what):
        """A failure found otherwise (a crash among many runs, say): printed and counted."""
        return self(False, what)

    def require(self, condition, what, detail=""):
        """A check the rest cannot do without (a tool that must run for there to be anything to
        check): when it fails, `detail` (a tool's output, say) is printed and the script ends with
        the summary and exit status 1."""
        if not self(condition, what):
            if detail:
                print(detail.rstrip(), flush=True)
            sys.exit(self.finish())
        return True

    def finish(self):
        """Prints "NAME: N passed, M failed"; returns the exit status: 1 if any check failed."""
        print(f"{self.name}: {self.passed} passed, {len(self.failures)} failed", flush=True)
        return 1 if self.failures else 0


class ScriptTest:
    """A script test under way: `args` (all of its command line), `build` and `source` (absolute,
    where the script takes them), the tools `sim`, `export` and `log` of the build, `work` (the
    working directory, the current one) and `check`, its Checklist."""

    def __init__(self, name, args, build, source, workdir):
        self.args = args
        self.check = Checklist(name)
        self.build = os.path.abspath(args.build) if build else None
        self.source = os.path.abspath(args.source) if source else None
        if build:
            tools = os.path.join(self.build, "tools")
            self.sim = os.path.join(tools, "dem-sim")
            self.export = os.path.join(tools, "dem-export")
            self.log = os.path.join(tools, "dem-log")
        self.work, self.temporary = None, False
        if workdir:
            if args.workdir:
                self.work = os.path.abspath(args.workdir)
                shutil.rmtree(self.work, ignore_errors=True)
                os.makedirs(self.work)
            else:
                slug = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
                self.work, self.temporary = tempfile.mkdtemp(prefix=f"dem-{slug}-"), True
            os.chdir(self.work)

    def finish(self):
        """The summary line and the exit status; a temporary working directory is removed when
        every check passed (it is kept, and named, when one failed)."""
        status = self.check.finish()
        if self.temporary:
            if status == 0:
                os.chdir(os.path.dirname(self.work))
                shutil.rmtree(self.work, ignore_errors=True)
            else:
                print(f"files kept in {self.work}")
        return status


def setup(doc, name, arguments=None, build=True, source=False, workdir=True):
    """Parses the command line, BUILD_DIR [SOURCE_DIR] [--workdir DIR] and what `arguments(parser)`
    adds, and starts the test in a fresh working directory: DIR emptied, or a new temporary one.
    `doc` (the script's docstring) is its --help; `name` starts its summary line."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    if build:
        ap.add_argument("build", metavar="BUILD_DIR",
                        help="the CMake build directory (tools/dem-sim, tools/dem-export, tools/dem-log)")
    if source:
        ap.add_argument("source", metavar="SOURCE_DIR", help="the project's source tree")
    if workdir:
        ap.add_argument("--workdir", metavar="DIR",
                        help="where the test's files go, emptied first (default: a new temporary "
                             "directory, removed when every check passes)")
    if arguments:
        arguments(ap)
    return ScriptTest(name, ap.parse_args(), build, source, workdir)


def run(args, timeout=900, **kw):
    """A tool's run, its output captured as text; a hung tool fails the test after `timeout` s."""
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def digest(path):
    """SHA-256 of a file's bytes: proof that a file was left as it was."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()
