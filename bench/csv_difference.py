#!/usr/bin/env python3
"""Largest difference between two CSV outputs of rotordrive (same columns, same rows).

Usage: csv_difference.py BEFORE.csv AFTER.csv

Prints, per numeric column, the largest absolute difference and the largest
difference relative to the column's largest magnitude; text cells must agree.
Standard library only.
"""
import csv
import sys


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


def main(before, after):
    a, b = rows(before), rows(after)
    if a[0] != b[0] or len(a) != len(b):
        sys.exit(f"different headers or row counts: {len(a)} vs {len(b)} rows")
    worst = (0.0, "")
    for c, name in enumerate(a[0]):
        diff, scale, text = 0.0, 0.0, 0
        for ra, rb in zip(a[1:], b[1:]):
            try:
                x, y = float(ra[c]), float(rb[c])
            except ValueError:
                text += ra[c] != rb[c]
                continue
            diff = max(diff, abs(x - y))
            scale = max(scale, abs(x), abs(y))
        rel = diff / scale if scale > 0 else 0.0
        worst = max(worst, (rel, name))
        print(f"{name:40s} max |diff| {diff:.3e}   relative to column max {rel:.3e}"
              + (f"   {text} text cells differ" if text else ""))
    print(f"largest relative difference: {worst[0]:.3e} in `{worst[1]}`")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
