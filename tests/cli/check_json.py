#!/usr/bin/env python3
"""Every JSON text dem2d writes parses, whatever it carries.

* `dem-log --json` of every frozen sample (schema 1.0 to 1.3) and of a fresh run is one JSON array
  whose events all have index, step, time, wall_clock, kind and an object as detail.
* A run that stops on an error whose message is far longer than the event table's cell (its path
  full of characters that JSON escaping inflates six-fold, and four-byte characters) stores a
  detail that fits, parses, says how much was cut, and begins with the error itself.

Usage: check_json.py BUILD_DIR SOURCE_DIR [--workdir DIR]
"""
import json
import os
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import run, setup  # noqa: E402
CELL = 4095  # bytes of an event detail (schemas/run-file.md: 4096 with the NUL)


def events_of(log, path):
    r = run([log, path, "--json"])
    try:
        events = json.loads(r.stdout)
    except json.JSONDecodeError as e:
        return r.returncode, None, str(e)
    return r.returncode, events, ""


def well_formed(events):
    keys = {"index", "step", "time", "wall_clock", "kind", "detail"}
    return isinstance(events, list) and events and all(
        set(e) == keys and isinstance(e["detail"], dict) for e in events)


def main():
    t = setup(__doc__, "JSON outputs", source=True)
    sim, log, check = t.sim, t.log, t.check
    data = os.path.join(t.source, "tests", "data")

    for minor in range(4):
        sample = os.path.join(data, f"run-schema-1.{minor}.h5")
        rc, events, why = events_of(log, sample)
        check(rc == 0 and well_formed(events), f"dem-log --json of the 1.{minor} sample parses {why}")

    r = run([sim, "-q", "--N", "64", "--phi", "0.8", "--relax-ke", "1e-5", "--steps", "200",
             "--sample-interval", "50", "--checkpoint-interval", "100", "--out", "fresh.h5"])
    rc, events, why = events_of(log, "fresh.h5")
    check(r.returncode == 0 and rc == 0 and well_formed(events)
          and [e["kind"] for e in events][:2] == ["created", "prepared"],
          f"dem-log --json of a fresh run parses {why}")

    # The error message names the run file, whose path here is 4 folders of 200 control
    # characters and 12 four-byte characters: about 4900 bytes once escaped.
    folder = "/".join(["\x01" * 200 + "\U0001F600" * 12] * 4)
    os.makedirs(folder)
    out = os.path.join(folder, "run.h5")
    r = run([sim, "-q", "--N", "64", "--phi", "0.9", "--relax-ke", "1e-5", "--shear-rate", "0.5",
             "--steps", "2000", "--sample-interval", "1", "--overlap-guard", "0.02", "--out", out])
    check(r.returncode == 1 and "overlap" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "the run stops on the overlap guard with a one-line error")
    with h5py.File(out, "r") as f:
        stored = f["events/detail"][-1]
        kind = f["events/kind"][-1].decode()
    check(kind == "stopped" and len(stored) <= CELL,
          f"the stop is recorded within the cell ({len(stored)} <= {CELL} bytes)")
    try:
        detail = json.loads(stored.decode("utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        detail = {"error": str(e)}
    message = detail.get("message", "")
    check(detail.get("reason") == "error" and message.startswith("step ")
          and "overlap" in message and message.endswith(" bytes cut]"),
          f"the stored detail parses, begins with the error and says it was cut: {message[:60]!r}"
          f"...{message[-24:]!r}")
    check("\ufffd" not in message, "no character was cut in two")
    rc, events, why = events_of(log, out)
    check(rc == 0 and well_formed(events), f"dem-log --json of that run parses {why}")
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
