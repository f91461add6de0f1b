"""Independent implementation of robust statistics (method §10.9, revised again): the
reference's points are scored by their studentized residuals xi / sqrt(1 - leverage)
of the current fit and leave its window fits one at a time, worst score first, against a
scale fixed from the first pass; other sensors are judged on the residuals of the final
fits. Written from the method's description (docs/method.md) alone, on top of analyze.py's loading, correction, windows
and statistics. Prints the results table, or with --residuals the residual export with
its `excluded` column. Positions only (range, azimuth, elevation).

    python3 robust.py FILES... [--reference R] [--order L] [--window W] [--residuals]
"""

import math

import numpy as np

from analyze import (COLUMNS, RESIDUAL_COLUMNS, complete_in_window, correct, covered, load, param_stats,
                     parse_args, sensors_in_order, unwrap, windows_for, write_table)

LIMIT = 5 * 1.4826


def fit_on(times, values, L, tc, h):
    """method §4 on the points given, with the window's own t_c and h."""
    A = np.vander((times - tc) / h, L + 1, increasing=True)
    G = np.linalg.cholesky(A.T @ A)
    c = np.linalg.solve(G.T, np.linalg.solve(G, A.T @ values))
    return lambda t: np.vander((np.asarray(t) - tc) / h, L + 1, increasing=True) @ c


def leverages(times, L, tc, h):
    """l_i = ||G^-1 phi(u_i)||^2 with G the Cholesky factor of A^T A of exactly these points."""
    A = np.vander((times - tc) / h, L + 1, increasing=True)
    G = np.linalg.cholesky(A.T @ A)
    Z = np.linalg.solve(G, A.T)
    return np.sum(Z * Z, axis=0)


def studentized(res, lev):
    """eta = xi / sqrt(1 - l); rows with 1 - l <= 1e-12 have none (NaN: neither pooled nor scored)."""
    gap = 1.0 - lev
    out = np.full(res.shape, np.nan)
    ok = gap > 1e-12
    out[ok] = res[ok] / np.sqrt(gap[ok])[:, None]
    return out


def rule(values):
    """(median, c) of method §10.9 step 1, or None when MAD = 0 or there are no values."""
    x = np.asarray(values, dtype=float)
    x = x[~np.isnan(x)]
    if len(x) == 0:
        return None
    med = float(np.median(x))
    mad = float(np.median(np.abs(x - med)))
    return (med, LIMIT * mad) if mad > 0 else None


def fits_of(w, keep, L, tc, h):
    k = w[keep]
    return (fit_on(k[:, 0], k[:, 1], L, tc, h), fit_on(k[:, 0], unwrap(k[:, 2]), L, tc, h),
            fit_on(k[:, 0], k[:, 3], L, tc, h))


def residuals_of(m, fr, fa, fe):
    """Range (m), azimuth and elevation (deg) residuals of rows m, NaN where not measured."""
    t = m[:, 0]
    dz = m[:, 2] - fa(t)
    dz = dz - 2 * math.pi * np.round(dz / (2 * math.pi))
    return np.column_stack([m[:, 1] - fr(t), np.degrees(dz), np.degrees(m[:, 3] - fe(t))])


def scores(res, rules):
    """max_p |ξ_p − med_p| / c_p over the parameters with c_p > 0, per row."""
    out = np.full(len(res), -np.inf)
    for p, r in enumerate(rules):
        if r is None:
            continue
        s = np.abs(res[:, p] - r[0]) / r[1]
        s = np.where(np.isnan(s), -np.inf, s)
        out = np.maximum(out, s)
    return out


def analyze_robust(paths, reference=None, L=7, W=40, residual_rows=None):
    tracks, mounts, att = load(paths)
    data = correct(tracks, mounts, att)
    reference, order = sensors_in_order(data, reference)
    targets = sorted({t for s, t in data if s == reference}, key=lambda t: t.encode())
    windows = []  # (number, target, points)
    number = 0
    for target in targets:
        ref = data[(reference, target)]
        for a, b in windows_for(ref[:, 0], W, L):
            number += 1
            windows.append((number, target, ref[a:b + 1]))
    # Step 2: the reference's scale from the first pass, fixed from here on.
    first = []
    for _, _, w in windows:
        tc, h = (w[0, 0] + w[-1, 0]) / 2, (w[-1, 0] - w[0, 0]) / 2
        xi = residuals_of(w, *fits_of(w, np.ones(len(w), bool), L, tc, h))
        first.append(studentized(xi, leverages(w[:, 0], L, tc, h)))
    pooled_first = np.vstack(first)
    rules = [rule(pooled_first[:, p]) for p in range(3)]
    # Step 3: one point at a time.
    final = []  # (number, target, w, keep, fits)
    for number, target, w in windows:
        tc, h = (w[0, 0] + w[-1, 0]) / 2, (w[-1, 0] - w[0, 0]) / 2
        keep = np.ones(len(w), bool)
        dropped = False
        while True:
            fits = fits_of(w, keep, L, tc, h)
            idx = np.flatnonzero(keep)
            eta = studentized(residuals_of(w[idx], *fits), leverages(w[idx, 0], L, tc, h))
            s = scores(eta, rules)
            j = int(np.argmax(s))  # the earliest of equal scores
            if not s[j] > 1:
                break
            if keep.sum() - 1 < L + 2:
                dropped = True
                break
            keep[idx[j]] = False
        if not dropped:
            final.append((number, target, w, keep, fits))
    # Step 4: every sensor's residuals from the final fits.
    sets = {s: [] for s in order}  # sensor -> list of (number, target, times, residuals, reference_kept)
    for number, target, w, keep, fits in final:
        for s in order:
            m = covered(data, s, target, w)
            if m is None:
                continue
            if s in mounts:
                m = complete_in_window(m, mounts[s], att, *fits)
            kept = keep if s == reference else np.ones(len(m), bool)
            sets[s].append((number, target, m[:, 0], residuals_of(m, *fits), kept))
    # Step 5: every other sensor by its own pooled residuals.
    excluded = {}
    for s in order:
        if s == reference or not sets[s]:
            continue
        pooled = np.vstack([r for _, _, _, r, _ in sets[s]])
        own = [rule(pooled[:, p]) for p in range(3)]
        sets[s] = [(n, t, times, r, ~(scores(r, own) > 1)) for n, t, times, r, _ in sets[s]]
    rows = []
    ref_res = np.vstack([r[k] for _, _, _, r, k in sets[reference]])
    for s in order:
        if not sets[s]:
            continue
        res = np.vstack([r[k] for _, _, _, r, k in sets[s]])
        for p, (name, unit) in enumerate([("range", "m"), ("azimuth", "deg"), ("elevation", "deg")]):
            x = res[:, p]
            x = x[~np.isnan(x)]
            if len(x) == 0:
                continue
            row = param_stats(x, None if s == reference else ref_res[:, p][~np.isnan(ref_res[:, p])])
            row.update(sensor=s, parameter=name, unit=unit)
            rows.append(row)
    if residual_rows is not None:
        for number, target, _, _, _ in final:
            for s in order:
                for n, t, times, r, k in sets[s]:
                    if n != number:
                        continue
                    for i in range(len(times)):
                        residual_rows.append({"window": n, "target": t, "sensor": s, "time_s": times[i],
                                              "range_residual_m": r[i, 0], "azimuth_residual_deg": r[i, 1],
                                              "elevation_residual_deg": r[i, 2], "excluded": not k[i]})
    return rows


if __name__ == "__main__":
    args = parse_args(__doc__, [("--residuals", "write the residual export (not the results table)")])
    residual_rows = [] if args.residuals else None
    rows = analyze_robust(args.files, args.reference, args.order, args.window, residual_rows)
    if args.residuals:
        write_table(RESIDUAL_COLUMNS + ["excluded"], residual_rows)
    else:
        write_table(COLUMNS, rows)
