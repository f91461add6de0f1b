"""Checks two results tables agree to method §7's tolerance and prints how closely.

python3 bench/peer/compare_tables.py OURS.csv THEIRS.csv
Numbers within 1e-9 relative plus 1e-9 absolute, every other field exactly.
Exits 1 on the first disagreement.
"""
import csv
import sys


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


def main():
    ours, theirs = rows(sys.argv[1]), rows(sys.argv[2])
    if ours[0] != theirs[0] or len(ours) != len(theirs):
        sys.exit(f"tables differ in shape: {len(ours)} vs {len(theirs)} rows")
    worst = 0.0
    for a, b in zip(ours[1:], theirs[1:]):
        for column, x, y in zip(ours[0], a, b):
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                if x != y:
                    sys.exit(f"{a[0]} {a[1]} {column}: {x!r} vs {y!r}")
                continue
            tolerance = 1e-9 * abs(fy) + 1e-9
            worst = max(worst, abs(fx - fy) / tolerance)
            if worst > 1.0:
                sys.exit(f"{a[0]} {a[1]} {column}: {x} vs {y}")
    print(f"tables agree: largest difference {100 * worst:.1f} % of the tolerance")


if __name__ == "__main__":
    main()
