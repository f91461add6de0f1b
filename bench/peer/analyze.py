#!/usr/bin/env python3
"""An independent method §1-§7 implementation with numpy/scipy, used to cross-check
Boresight's results table (tests/data and `python3 bench/peer/analyze.py FILES...`).

Written from the method's description (docs/method.md) alone; it does not share code or structure with the Rust crate.
Only valid input is handled: it is a checker, not a loader of damaged files.
"""
import csv
import math
import os
import sys

import numpy as np
from scipy import stats


def read_rows(path):
    with open(path, encoding="utf-8-sig", newline="") as f:
        lines = [l for l in f.read().splitlines() if l.strip() and not l.startswith("#")]
    rows = list(csv.reader(lines))
    header = [h.strip().lower() for h in rows[0]]
    return header, [[c.strip() for c in r] for r in rows[1:]]


def load(paths):
    tracks, mounts, attitude = {}, {}, []
    for path in paths:
        header, rows = read_rows(path)
        col = {name: i for i, name in enumerate(header)}
        if "x_m" in col and "time_s" not in col:
            for r in rows:
                mounts[r[col["sensor"]]] = np.array([float(r[col[k]]) for k in ("x_m", "y_m", "z_m")])
        elif "heading_deg" in col:
            for r in rows:
                attitude.append([float(r[col[k]]) for k in ("time_s", "heading_deg", "pitch_deg", "roll_deg")])
        else:
            stem = os.path.splitext(os.path.basename(path))[0]
            for r in rows:
                sensor = r[col["sensor"]] if "sensor" in col else stem
                target = r[col["target"]] if "target" in col else "1"

                # method §12: an absent column or an empty field is not measured (NaN).
                def value(name, scale=1.0):
                    if name not in col or r[col[name]] == "":
                        return None
                    return float(r[col[name]]) * scale

                def first(*options):
                    for name, scale in options:
                        v = value(name, scale)
                        if v is not None:
                            return v
                    return math.nan

                rng = first(("range_m", 1.0), ("range_km", 1000.0))
                az = first(("azimuth_deg", math.pi / 180), ("azimuth_rad", 1.0))
                el = first(("elevation_deg", math.pi / 180), ("elevation_rad", 1.0))
                tracks.setdefault((sensor, target), []).append((float(r[col["time_s"]]), rng, az, el))
    for key in tracks:
        tracks[key] = np.array(sorted(tracks[key]))
    attitude = np.array(sorted(attitude)) if attitude else None
    return tracks, mounts, attitude


def attitude_at(att, t):
    if att is None:
        return 0.0, 0.0, 0.0
    ts = att[:, 0]
    if t <= ts[0]:
        return tuple(np.radians(att[0, 1:]))
    if t >= ts[-1]:
        return tuple(np.radians(att[-1, 1:]))
    i = np.searchsorted(ts, t, side="right") - 1
    f = (t - ts[i]) / (ts[i + 1] - ts[i])
    dh = (att[i + 1, 1] - att[i, 1] + 180.0) % 360.0 - 180.0
    h = att[i, 1] + f * dh
    p = att[i, 2] + f * (att[i + 1, 2] - att[i, 2])
    b = att[i, 3] + f * (att[i + 1, 3] - att[i, 3])
    return math.radians(h), math.radians(p), math.radians(b)


def rotation(h, p, b):
    B = np.array([[math.cos(b), -math.sin(b), 0], [math.sin(b), math.cos(b), 0], [0, 0, 1]])
    P = np.array([[1, 0, 0], [0, math.cos(p), -math.sin(p)], [0, math.sin(p), math.cos(p)]])
    H = np.array([[math.cos(h), 0, -math.sin(h)], [0, 1, 0], [math.sin(h), 0, math.cos(h)]])
    return B @ P @ H


def correct(tracks, mounts, att):
    out = {}
    for (sensor, target), data in tracks.items():
        if sensor not in mounts:
            out[(sensor, target)] = data
            continue
        rows = []
        for t, r, az, el in data:
            if math.isnan(r) or math.isnan(az) or math.isnan(el):
                # method §12: corrected later, inside each window that covers it.
                rows.append((t, r, az, el))
                continue
            o = mounts[sensor] @ rotation(*attitude_at(att, t))
            q = np.array([r * math.cos(el) * math.sin(az), r * math.sin(el), r * math.cos(el) * math.cos(az)]) + o
            rows.append((t, np.linalg.norm(q), math.atan2(q[0], q[2]) % (2 * math.pi), math.atan2(q[1], math.hypot(q[0], q[2]))))
        out[(sensor, target)] = np.array(rows)
    return out


def complete_in_window(m, mount, att, fr, fa, fe):
    """method §12: each incomplete row of a mounted sensor, its missing coordinates taken
    from the window's predicted target as the sensor sees it, then corrected; the
    coordinates it lacked stay NaN."""
    out = m.copy()
    for k, (t, r, az, el) in enumerate(m):
        missing = [math.isnan(v) for v in (r, az, el)]
        if not any(missing):
            continue
        o = mount @ rotation(*attitude_at(att, t))
        rh, ah, eh = float(fr([t])[0]), float(fa([t])[0]), float(fe([t])[0])
        p = np.array([rh * math.cos(eh) * math.sin(ah), rh * math.sin(eh), rh * math.cos(eh) * math.cos(ah)])
        v = p - o
        seen = (np.linalg.norm(v), math.atan2(v[0], v[2]) % (2 * math.pi), math.atan2(v[1], math.hypot(v[0], v[2])))
        r2, a2, e2 = [s if miss else x for x, s, miss in zip((r, az, el), seen, missing)]
        q = np.array([r2 * math.cos(e2) * math.sin(a2), r2 * math.sin(e2), r2 * math.cos(e2) * math.cos(a2)]) + o
        fixed = (np.linalg.norm(q), math.atan2(q[0], q[2]) % (2 * math.pi), math.atan2(q[1], math.hypot(q[0], q[2])))
        out[k, 1:] = [math.nan if miss else x for x, miss in zip(fixed, missing)]
    return out


def windows_for(times, W, L):
    steps = np.diff(times)
    med = np.median(steps) if len(steps) else 0.0
    cuts = [0] + [i + 1 for i, s in enumerate(steps) if s > 5 * med] + [len(times)]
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


def fit(times, values, L):
    tc, h = (times[0] + times[-1]) / 2, (times[-1] - times[0]) / 2
    A = np.vander((times - tc) / h, L + 1, increasing=True)
    G = np.linalg.cholesky(A.T @ A)
    c = np.linalg.solve(G.T, np.linalg.solve(G, A.T @ values))
    return lambda t: np.vander((np.asarray(t) - tc) / h, L + 1, increasing=True) @ c


def unwrap(az):
    out = [az[0]]
    for a in az[1:]:
        out.append(a - 2 * math.pi * round((a - out[-1]) / (2 * math.pi)))
    return np.array(out)


def param_stats(x, ref=None):
    n = len(x)
    row = {"n": n}
    if n < 2:
        row["verdict"] = "undetermined" if ref is not None else "reference"
        return row
    mean, sd = x.mean(), x.std(ddof=1)
    se = sd / math.sqrt(n)
    q = stats.t.ppf(0.975, n - 1)
    row.update(bias=mean, precision=sd, std_error=se, ci95_low=mean - q * se, ci95_high=mean + q * se)
    if sd > 0:
        z = np.sort((x - mean) / sd)
        cdf = stats.norm.cdf(z)
        i = np.arange(1, n + 1)
        d = max(np.max(i / n - cdf), np.max(cdf - (i - 1) / n))
        row.update(ks_d=d, ks_threshold=1.36 / math.sqrt(n - 1))
        row["ks_pass"] = d <= row["ks_threshold"]
        if n >= 20:
            k = min(20, n // 5)
            edges = stats.norm.ppf(np.arange(1, k) / k)
            counts = np.bincount(np.searchsorted(edges, z, side="right"), minlength=k)
            e = n / k
            chi2 = float(np.sum((counts - e) ** 2 / e))
            thr = stats.chi2.ppf(0.99, k - 3)
            row.update(chi2=chi2, chi2_dof=k - 3, chi2_threshold=thr, chi2_pass=chi2 < thr)
    if ref is None:
        row["verdict"] = "reference"
        return row
    n2 = len(ref)
    nu = n + n2 - 2
    pooled = ((n - 1) * sd**2 + (n2 - 1) * ref.std(ddof=1) ** 2) / nu * (1 / n + 1 / n2)
    if pooled <= 0:
        row["verdict"] = "undetermined"
        return row
    t = (mean - ref.mean()) / math.sqrt(pooled)
    t1, t2 = stats.t.ppf(1 - 0.0005, nu), stats.t.ppf(1 - 0.005, nu)
    row.update(t=t, t_dof=nu, t_crit_01=t2, t_crit_001=t1, p_value=2 * stats.t.sf(abs(t), nu))
    row["verdict"] = "biased" if abs(t) > t1 else ("unbiased" if abs(t) <= t2 else "undetermined")
    return row


COLUMNS = "sensor,parameter,unit,n,bias,precision,std_error,ci95_low,ci95_high,ks_d,ks_threshold,ks_pass,chi2,chi2_dof,chi2_threshold,chi2_pass,t,t_dof,t_crit_01,t_crit_001,p_value,verdict".split(",")


def sensors_in_order(data, reference=None):
    """method §3/§7: the reference (default: most measurements, ties by name), then the
    other sensors in byte order."""
    sensors = sorted({s for s, _ in data}, key=lambda s: s.encode())
    counts = {s: sum(len(v) for (s2, _), v in data.items() if s2 == s) for s in sensors}
    if reference is None:
        # method §12: only a sensor with every row complete can be the reference.
        complete = [s for s in sensors if all(not np.isnan(v[:, 1:]).any() for (s2, _), v in data.items() if s2 == s)]
        best = max(counts[s] for s in complete)
        reference = sorted([s for s in complete if counts[s] == best], key=lambda s: s.encode())[0]
    return reference, [reference] + [s for s in sensors if s != reference]


def covered(data, sensor, target, w):
    """method §5: the sensor's measurements of the target within the window's span, or None."""
    if (sensor, target) not in data:
        return None
    m = data[(sensor, target)]
    m = m[(m[:, 0] >= w[0, 0]) & (m[:, 0] <= w[-1, 0])]
    return m if len(m) else None


RESIDUAL_COLUMNS = "window,target,sensor,time_s,range_residual_m,azimuth_residual_deg,elevation_residual_deg".split(",")


def analyze(paths, reference=None, L=7, W=40, residuals=None):
    """The results rows; with a list `residuals`, the method §7 residual rows go into it
    (NaN where a row did not measure, method §12)."""
    tracks, mounts, att = load(paths)
    data = correct(tracks, mounts, att)
    reference, order = sensors_in_order(data, reference)
    pooled = {s: [[], [], []] for s in order}
    targets = sorted({t for s, t in data if s == reference}, key=lambda t: t.encode())
    number = 0
    for target in targets:
        ref = data[(reference, target)]
        for a, b in windows_for(ref[:, 0], W, L):
            number += 1
            w = ref[a : b + 1]
            fr, fa, fe = fit(w[:, 0], w[:, 1], L), fit(w[:, 0], unwrap(w[:, 2]), L), fit(w[:, 0], w[:, 3], L)
            for s in order:
                m = covered(data, s, target, w)
                if m is None:
                    continue
                if s in mounts:
                    m = complete_in_window(m, mounts[s], att, fr, fa, fe)
                t = m[:, 0]
                pooled[s][0].extend(m[:, 1] - fr(t))
                dz = m[:, 2] - fa(t)
                dz = dz - 2 * math.pi * np.round(dz / (2 * math.pi))
                pooled[s][1].extend(np.degrees(dz))
                pooled[s][2].extend(np.degrees(m[:, 3] - fe(t)))
                if residuals is not None:
                    for k in range(len(t)):
                        residuals.append({"window": number, "target": target, "sensor": s, "time_s": t[k],
                                          "range_residual_m": m[k, 1] - fr(t)[k],
                                          "azimuth_residual_deg": float(np.degrees(dz[k])),
                                          "elevation_residual_deg": float(np.degrees(m[k, 3] - fe(t)[k]))})
    rows = []
    refres = [np.array(v) for v in pooled[reference]]
    for s in order:
        if not pooled[s][0]:
            continue
        for p, (name, unit) in enumerate([("range", "m"), ("azimuth", "deg"), ("elevation", "deg")]):
            x = np.array(pooled[s][p])
            x = x[~np.isnan(x)]
            if len(x) == 0:
                continue  # method §12: never measured, no row
            row = param_stats(x, None if s == reference else refres[p])
            row.update(sensor=s, parameter=name, unit=unit)
            rows.append(row)
    return rows


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, str):
        return v
    return repr(float(v))


def parse_args(doc, flags=()):
    """The peers' common command line: FILES... [--reference R] [--order L] [--window W]."""
    import argparse

    parser = argparse.ArgumentParser(description=doc)
    parser.add_argument("files", nargs="+")
    parser.add_argument("--reference")
    parser.add_argument("--order", type=int, default=7)
    parser.add_argument("--window", type=int, default=40)
    for flag, help_text in flags:
        parser.add_argument(flag, action="store_true", help=help_text)
    return parser.parse_args()


def write_table(columns, rows):
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(columns)
    for row in rows:
        out.writerow([fmt(row.get(c)) for c in columns])


if __name__ == "__main__":
    args = parse_args(__doc__, [("--residuals", "write the residual export (not the results table)")])
    residuals = [] if args.residuals else None
    rows = analyze(args.files, args.reference, args.order, args.window, residuals)
    if args.residuals:
        write_table(RESIDUAL_COLUMNS, residuals)
    else:
        write_table(COLUMNS, rows)
