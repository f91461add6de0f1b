#!/usr/bin/env python3
"""Prints the README's Table-1-style comparison (set vs estimated bias and precision,
per target and sensor) for the paper scenarios. Needs a built `boresight`:

    python3 scripts/table1.py target/release/boresight
"""
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/boresight"
for scenario in ["paper-set1", "paper-set2"]:
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([binary, "simulate", scenario, "--out", d, "--seed", "1"], check=True, capture_output=True)
        files = sorted(str(p) for p in Path(d).glob("*.csv"))
        per_target = Path(d) / "per-target.out"
        subprocess.run([binary, "analyze", *files, "--per-target", str(per_target)], check=True, capture_output=True)
        truth = {s["name"]: s for s in json.load(open(Path(d) / "truth.json"))["sensors"]}
        rows = list(csv.DictReader(open(per_target)))
    print(f"\n**{scenario}** (seed 1; `boresight simulate {scenario} --seed 1`)\n")
    print("| target | sensor | set σ r / θ / φ | set bias r / θ / φ | range bias (m) | range precision (m) | azimuth bias (°) | azimuth precision (°) | elevation bias (°) | elevation precision (°) | verdicts r / θ / φ |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for target in ["cv", "ca"]:
        for sensor in ["high", "low"]:
            r = {x["parameter"]: x for x in rows if x["target"] == target and x["sensor"] == sensor}
            noise, bias = truth[sensor]["noise"], truth[sensor]["bias"]
            cells = []
            for p, fmt in [("range", "{:.1f}"), ("azimuth", "{:.3f}"), ("elevation", "{:.3f}")]:
                b = float(r[p]["bias"])
                cells += [fmt.format(0.0 if abs(b) < 1e-9 else b), fmt.format(float(r[p]["precision"]))]
            verdicts = " / ".join(r[p]["verdict"] for p in ["range", "azimuth", "elevation"])
            print(f"| {target} | {sensor} | {noise[0]:g} m / {noise[1]:g}° / {noise[2]:g}° | {bias[0]:g} m / {bias[1]:g}° / {bias[2]:g}° | " + " | ".join(cells) + f" | {verdicts} |")
