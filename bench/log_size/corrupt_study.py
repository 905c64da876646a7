#!/usr/bin/env python3
"""Damage a file many ways and see whether its reader refuses it or reads wrong data silently.

For each reference file (an .lpl, or a deep EXR written by deep_exr_compare), flips one byte
(all its bits, then only the lowest) at evenly spaced positions and truncates at evenly spaced
lengths; each damaged copy is read by
`deep_exr_compare --verify REFERENCE COPY` in its own process, which exits 0 (same data), 3
(refused with a message) or 4 (different data, no error). A signal is a crash, a timeout a hang.
Appends one row per (file, damage kind, outcome) to the --csv file, and one row per damaged
copy (file, damage, byte position or length, outcome) to its "_trials" sibling. Standard
library only.
"""

import argparse
import collections
import csv
import subprocess
import tempfile
from pathlib import Path

OUTCOMES = {0: "unchanged", 3: "refused", 4: "silently different"}


def trial(tool, reference, data, suffix):
    with tempfile.NamedTemporaryFile(suffix=suffix) as copy:
        copy.write(data)
        copy.flush()
        try:
            result = subprocess.run([tool, "--verify", reference, copy.name],
                                    capture_output=True, timeout=120, check=False)
        except subprocess.TimeoutExpired:
            return "hang"
    if result.returncode < 0:
        return "crash"
    return OUTCOMES.get(result.returncode, f"exit {result.returncode}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", required=True, help="deep_exr_compare")
    parser.add_argument("--flips", type=int, default=100)
    parser.add_argument("--truncations", type=int, default=20)
    parser.add_argument("--csv", type=Path, required=True)
    parser.add_argument("files", nargs="+", type=Path)
    args = parser.parse_args()
    rows, trials = [], []
    for path in args.files:
        original = path.read_bytes()
        size = len(original)
        tally = collections.Counter()
        for kind, mask in (("flip byte", 0xFF), ("flip bit", 0x01)):
            for i in range(args.flips):
                at = (2 * i + 1) * size // (2 * args.flips)
                damaged = bytearray(original)
                damaged[at] ^= mask
                outcome = trial(args.tool, path, bytes(damaged), path.suffix)
                tally[kind, outcome] += 1
                trials.append({"file": path.name, "damage": kind, "at": at, "outcome": outcome})
        for i in range(args.truncations):
            length = i * size // args.truncations
            outcome = trial(args.tool, path, original[:length], path.suffix)
            tally["truncate", outcome] += 1
            trials.append({"file": path.name, "damage": "truncate", "at": length,
                           "outcome": outcome})
        for (kind, outcome), count in sorted(tally.items()):
            rows.append({"file": path.name, "bytes": size, "damage": kind,
                         "outcome": outcome, "count": count})
            print(f"corrupt_study.py: {path.name}: {kind}: {outcome}: {count}", flush=True)
    append(args.csv, ["file", "bytes", "damage", "outcome", "count"], rows)
    append(args.csv.with_name(args.csv.stem + "_trials.csv"),
           ["file", "damage", "at", "outcome"], trials)


def append(path, fields, rows):
    new = not path.exists()
    with open(path, "a", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=fields)
        if new:
            writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
