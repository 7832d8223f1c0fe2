"""What the script tests share: named checks that each pass or fail (all are run, the failures
are counted at the end), the tools run with a time limit, and file digests."""
import hashlib
import subprocess


class Checklist:
    """check(condition, what) prints "ok" or "FAIL" with `what` and remembers the failures."""

    def __init__(self):
        self.failures = []

    def __call__(self, condition, what):
        print(("ok   " if condition else "FAIL ") + what, flush=True)
        if not condition:
            self.failures.append(what)
        return bool(condition)

    def finish(self, all_passed):
        """The script's exit status: 1 after printing how many failed, else 0 after `all_passed`."""
        if self.failures:
            print(f"{len(self.failures)} failed")
            return 1
        print(all_passed)
        return 0


def run(args, timeout=900, **kw):
    """A tool's run, its output captured as text; a hung tool fails the test after `timeout` s."""
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def digest(path):
    """SHA-256 of a file's bytes: proof that a file was left as it was."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()
