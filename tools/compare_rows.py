#!/usr/bin/env python3
"""Compares the per-scenario result rows of two `g2dp simulate` output folders (or CSV files).

Usage: tools/compare_rows.py BEFORE AFTER [--ignore COL,...]

Rows are matched by (scenario_id, mode); every column except the timing and provenance ones
(planner_ms*, *_ms, wall time, error text) must be equal as text. Prints one line per differing
row and column, then 'N rows identical, M differ'; exits 1 when any row differs or is missing.
Used to show that a refactoring left behaviour unchanged (docs/extending.md, "Behaviour check").
"""
import csv
import gzip
import os
import sys


def read_rows(path):
    if os.path.isdir(path):
        files = [os.path.join(path, f) for f in sorted(os.listdir(path))
                 if f.endswith(".csv") or f.endswith(".csv.gz")]
        if len(files) != 1:
            sys.exit(f"{path}: expected one rows CSV, found {len(files)}")
        path = files[0]
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", newline="") as f:
        rows = list(csv.DictReader(f))
    return {(r["scenario_id"], r["mode"]): r for r in rows}


def timing(column):
    return column.endswith("_ms") or "_ms_" in column or column in ("wall_s", "error")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    ignore = set()
    if "--ignore" in sys.argv:
        ignore = set(sys.argv[sys.argv.index("--ignore") + 1].split(","))
        args = [a for a in args if a != sys.argv[sys.argv.index("--ignore") + 1]]
    if len(args) != 2:
        sys.exit(__doc__)
    before, after = read_rows(args[0]), read_rows(args[1])
    same = differ = 0
    for key in sorted(set(before) | set(after)):
        if key not in before or key not in after:
            print(f"{key}: only in {'after' if key not in before else 'before'}")
            differ += 1
            continue
        b, a = before[key], after[key]
        diffs = [c for c in b if c in a and not timing(c) and c not in ignore and b[c] != a[c]]
        if diffs:
            differ += 1
            for c in diffs:
                print(f"{key[0]} {key[1]} {c}: {b[c]} -> {a[c]}")
        else:
            same += 1
    print(f"{same} rows identical, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
