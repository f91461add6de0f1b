#!/usr/bin/env python3
"""The method §1-§7 analysis the way a competent engineer would write it with pandas,
numpy and scipy: vectorised loading and position correction, all windows of one length
fitted by one batched Cholesky solve, residuals evaluated for all measurements at once. Used as the performance peer (`boresight bench` is the Rust side); its
results table matches `analyze.py` and Boresight on the simulated trials.
Only valid input is handled. Statistics and table format come from analyze.py.

    python3 bench/peer/analyze_fast.py FILES... [--order L] [--window W] [--reference NAME]
"""
import argparse
import csv
import os
import sys
import time

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# The statistics and the table format are the row-by-row cross-check's (already
# vectorised); only loading, correction and the fits differ.
from analyze import COLUMNS, fmt, param_stats  # noqa: E402

TAU = 2 * np.pi


def load(paths):
    tracks, mounts, attitude = [], {}, []
    for path in paths:
        df = pd.read_csv(path, comment="#", skipinitialspace=True, dtype={"sensor": str, "target": str})
        df.columns = [c.strip().lower() for c in df.columns]
        cols = set(df.columns)
        if {"time_s", "heading_deg"} <= cols:
            attitude.append(df[["time_s", "heading_deg", "pitch_deg", "roll_deg"]])
        elif {"x_m", "y_m", "z_m"} <= cols and "time_s" not in cols:
            for row in df.itertuples():
                mounts[str(row.sensor)] = np.array([row.x_m, row.y_m, row.z_m], dtype=float)
        else:
            out = pd.DataFrame({"time_s": df["time_s"].astype(float)})
            out["sensor"] = df["sensor"].astype(str) if "sensor" in cols else os.path.splitext(os.path.basename(path))[0]
            out["target"] = df["target"].astype(str) if "target" in cols else "1"
            out["r"] = df["range_m"] if "range_m" in cols else df["range_km"] * 1000.0
            out["az"] = np.radians(df["azimuth_deg"]) if "azimuth_deg" in cols else df["azimuth_rad"]
            out["el"] = np.radians(df["elevation_deg"]) if "elevation_deg" in cols else df["elevation_rad"]
            tracks.append(out)
    tracks = pd.concat(tracks, ignore_index=True)
    # Sorting on integer codes (names in byte order) rather than on the strings.
    sensor_codes, sensor_names = pd.factorize(tracks["sensor"], sort=True)
    target_codes, target_names = pd.factorize(tracks["target"], sort=True)
    order = np.lexsort((tracks["time_s"].to_numpy(), target_codes, sensor_codes))
    tracks = tracks.take(order)
    tracks["scode"], tracks["tcode"] = sensor_codes[order], target_codes[order]
    tracks.attrs["names"] = (list(sensor_names), list(target_names))
    att = pd.concat(attitude).sort_values("time_s").to_numpy(float) if attitude else None
    return tracks.reset_index(drop=True), mounts, att


def correct(tracks, mounts, att):
    """method §2, vectorised per sensor: the rows are sorted by sensor, so each sensor is
    one slice of plain arrays."""
    codes = tracks["scode"].to_numpy()
    names = tracks.attrs["names"][0]
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(codes)) + 1, [len(codes)]])
    time = tracks["time_s"].to_numpy()
    r, az, el = (tracks[c].to_numpy().copy() for c in ("r", "az", "el"))
    if att is not None:
        heading = np.unwrap(att[:, 1], period=360.0)
    for a, b in zip(cuts[:-1], cuts[1:]):
        v = mounts.get(names[codes[a]])
        if v is None:
            continue
        t = time[a:b]
        if att is None:
            h = p = bank = np.zeros_like(t)
        else:
            h, p, bank = (np.radians(np.interp(t, att[:, 0], col)) for col in (heading, att[:, 2], att[:, 3]))
        cb, sb, cp, sp, ch, sh = np.cos(bank), np.sin(bank), np.cos(p), np.sin(p), np.cos(h), np.sin(h)
        # Row vector v times B·P·H, expanded.
        x = v[0] * cb + v[1] * sb
        y1 = -v[0] * sb + v[1] * cb
        y = y1 * cp + v[2] * sp
        z1 = -y1 * sp + v[2] * cp
        ox, oy, oz = x * ch + z1 * sh, y, -x * sh + z1 * ch
        rr, aa, ee = r[a:b], az[a:b], el[a:b]
        qx = rr * np.cos(ee) * np.sin(aa) + ox
        qy = rr * np.sin(ee) + oy
        qz = rr * np.cos(ee) * np.cos(aa) + oz
        horizontal = np.hypot(qx, qz)
        r[a:b] = np.sqrt(qx * qx + qy * qy + qz * qz)
        az[a:b] = np.mod(np.arctan2(qx, qz), TAU)
        el[a:b] = np.arctan2(qy, horizontal)
    tracks["r"], tracks["az"], tracks["el"] = r, az, el
    return tracks


def tiles(times, W, L):
    steps = np.diff(times)
    if len(steps) == 0:
        return []
    cuts = np.concatenate([[0], np.nonzero(steps > 5 * np.median(steps))[0] + 1, [len(times)]])
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        m = b - a
        k = m // W
        if k == 0:
            if m >= L + 2:
                out.append((a, b - 1))
            continue
        for j in range(k):
            lo = a + j * W
            hi = b - 1 if j == k - 1 else lo + W - 1
            if hi - lo + 1 >= L + 2:
                out.append((lo, hi))
    return out


def fit_windows(windows, L):
    """method §4 for every window at once: one batched Cholesky solve per window length.
    `windows` is a list of (k_i, 4) arrays of reference rows (time, r, az, el); returns
    the coefficients (n, L+1, 3), the centres and the half-spans."""
    n = len(windows)
    coeffs = np.empty((n, L + 1, 3))
    centres, halves = np.empty(n), np.empty(n)
    lengths = np.array([len(w) for w in windows])
    powers = np.arange(L + 1)
    for m in np.unique(lengths):
        idx = np.nonzero(lengths == m)[0]
        T = np.stack([windows[i] for i in idx])  # (k, m, 4)
        t0, t1 = T[:, 0, 0], T[:, -1, 0]
        tc, h = (t0 + t1) / 2, (t1 - t0) / 2
        A = ((T[:, :, 0] - tc[:, None]) / h[:, None])[:, :, None] ** powers  # (k, m, L+1)
        At = A.transpose(0, 2, 1)
        Y = np.stack([T[:, :, 1], np.unwrap(T[:, :, 2], axis=1), T[:, :, 3]], axis=2)
        G = np.linalg.cholesky(At @ A)
        Z = np.linalg.solve(G, At @ Y)
        coeffs[idx] = np.linalg.solve(G.transpose(0, 2, 1), Z)
        centres[idx], halves[idx] = tc, h
    return coeffs, centres, halves


def analyze(paths, reference=None, L=7, W=40):
    tracks, mounts, att = load(paths)
    tracks = correct(tracks, mounts, att)
    sensor_names, target_names = tracks.attrs["names"]
    sensor_codes, target_codes = tracks["scode"].to_numpy(), tracks["tcode"].to_numpy()
    counts = dict(zip(sensor_names, np.bincount(sensor_codes, minlength=len(sensor_names))))
    sensors = sorted(counts, key=lambda s: s.encode())
    if reference is None:
        best = max(counts.values())
        reference = min((s for s in sensors if counts[s] == best), key=lambda s: s.encode())
    order = [reference] + [s for s in sensors if s != reference]
    # The rows are sorted by (sensor, target, time): each series is a slice, found from
    # integer codes without per-group copies.
    key = sensor_codes.astype(np.int64) * len(target_names) + target_codes
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(key)) + 1, [len(key)]])
    values = tracks[["time_s", "r", "az", "el"]].to_numpy()
    bounds = {
        (sensor_names[sensor_codes[a]], target_names[target_codes[a]]): (a, b) for a, b in zip(cuts[:-1], cuts[1:])
    }

    def series(s, t):
        lo_hi = bounds.get((s, t))
        return None if lo_hi is None else values[lo_hi[0] : lo_hi[1]]

    targets = sorted({t for s, t in bounds if s == reference}, key=lambda t: t.encode())
    windows, spans = [], {}
    for target in targets:
        ref = series(reference, target)
        first_window = len(windows)
        for a, b in tiles(ref[:, 0], W, L):
            windows.append(ref[a : b + 1])
        spans[target] = (first_window, len(windows))
    coeffs, centres, halves = fit_windows(windows, L)
    starts = np.array([w[0, 0] for w in windows])
    ends = np.array([w[-1, 0] for w in windows])
    powers = np.arange(L + 1)
    pooled = {s: [[], [], []] for s in order}
    for target in targets:
        lo_w, hi_w = spans[target]
        if hi_w == lo_w:
            continue
        for s in order:
            m = series(s, target)
            if m is None:
                continue
            t = m[:, 0]
            j = np.searchsorted(starts[lo_w:hi_w], t, side="right") - 1
            covered = j >= 0
            j = np.where(covered, j, 0) + lo_w
            covered &= t <= ends[j]
            c, j = m[covered], j[covered]
            if len(c) == 0:
                continue
            basis = ((c[:, 0] - centres[j]) / halves[j])[:, None] ** powers
            fit = np.einsum("nl,nlk->nk", basis, coeffs[j])
            dz = c[:, 2] - fit[:, 1]
            pooled[s][0].append(c[:, 1] - fit[:, 0])
            pooled[s][1].append(np.degrees(dz - TAU * np.round(dz / TAU)))
            pooled[s][2].append(np.degrees(c[:, 3] - fit[:, 2]))
    rows = []
    refres = [np.concatenate(p) for p in pooled[reference]]
    for s in order:
        if not pooled[s][0]:
            continue
        for p, (name, unit) in enumerate([("range", "m"), ("azimuth", "deg"), ("elevation", "deg")]):
            row = param_stats(np.concatenate(pooled[s][p]), None if s == reference else refres[p])
            row.update(sensor=s, parameter=name, unit=unit)
            rows.append(row)
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("files", nargs="+")
    parser.add_argument("--reference")
    parser.add_argument("--order", type=int, default=7)
    parser.add_argument("--window", type=int, default=40)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = analyze(args.files, args.reference, args.order, args.window)
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(COLUMNS)
    for row in rows:
        out.writerow([fmt(row.get(c)) for c in COLUMNS])
    print(f"analyze_fast: {time.perf_counter() - start:.2f} s after start-up", file=sys.stderr)
