"""method §9 calibrated table, written independently of Boresight with numpy/scipy.

python3 bench/peer/calibrated.py FILES... [--reference R] [--order L] [--window W]
Loading, correction and tiling come from analyze.py (already cross-checked); the §9
arithmetic is done here with explicit triangular solves (scipy.linalg), scipy's
log_ndtr for ln Φ, math.fsum for the compensated A² sum, and scipy's t and chi2.
Prints the calibrated table as CSV on stdout.
"""
import math

import numpy as np
from scipy import linalg, special, stats

from analyze import correct, covered, load, parse_args, sensors_in_order, unwrap, windows_for, write_table

COLUMNS = (
    "sensor,parameter,unit,n,windows,bias,precision_cal,se_own,se_fit,std_error_cal,"
    "ci95_low_cal,ci95_high_cal,t_cal,t_cal_dof,t_crit_01,t_crit_001,p_value_cal,verdict_cal,"
    "se_windows,se_windows_dof,ad_a2,ad_a2_star,ad_crit_05,ad_crit_01,ad_p,ad_pass,"
    "lof_x2,lof_dof,lof_p,lof_pass"
).split(",")
PARAMS = [("range", "m"), ("azimuth", "deg"), ("elevation", "deg")]


def design(t, tc, h, L):
    return np.vander((np.asarray(t) - tc) / h, L + 1, increasing=True)


def residuals(m, coeffs, tc, h, L):
    """method §5 residuals of measurements m (t, r, az, el) against three coefficient sets."""
    A = design(m[:, 0], tc, h, L)
    dr = m[:, 1] - A @ coeffs[0]
    da = m[:, 2] - A @ coeffs[1]
    da = da - 2 * math.pi * np.ceil((da - math.pi) / (2 * math.pi))  # into (-pi, pi]
    return [dr, np.degrees(da), np.degrees(m[:, 3] - A @ coeffs[2])]


def window_fit(w, L):
    tc, h = (w[0, 0] + w[-1, 0]) / 2, (w[-1, 0] - w[0, 0]) / 2
    A = design(w[:, 0], tc, h, L)
    G = np.linalg.cholesky(A.T @ A)
    ys = [w[:, 1], unwrap(w[:, 2]), w[:, 3]]
    coeffs = [linalg.solve_triangular(G.T, linalg.solve_triangular(G, A.T @ y, lower=True), lower=False) for y in ys]
    return tc, h, G, coeffs


def ad_p(a):
    if a >= 153.467:
        return 0.0
    if a >= 0.6:
        return math.exp(1.2937 - 5.709 * a + 0.0186 * a * a)
    if a >= 0.34:
        return math.exp(0.9177 - 4.279 * a - 1.38 * a * a)
    if a >= 0.2:
        return 1 - math.exp(-8.318 + 42.796 * a - 59.938 * a * a)
    return 1 - math.exp(-13.436 + 101.14 * a - 223.73 * a * a)


def analyze(paths, reference=None, L=7, W=40):
    tracks, mounts, att = load(paths)
    data = correct(tracks, mounts, att)
    reference, order = sensors_in_order(data, reference)
    # Per window: m, nu, RSS[p], RSS+[p] or None, per sensor (n, q, T, residuals[p]).
    windows = []
    targets = sorted({t for s, t in data if s == reference}, key=lambda t: t.encode())
    for target in targets:
        ref = data[(reference, target)]
        for a, b in windows_for(ref[:, 0], W, L):
            w = ref[a : b + 1]
            tc, h, G, coeffs = window_fit(w, L)
            per_sensor = {}
            for s in order:
                m = covered(data, s, target, w)
                if m is None:
                    continue
                X = linalg.solve_triangular(G, design(m[:, 0], tc, h, L).T, lower=True)  # columns G⁻¹φ(v_k)
                a_w = linalg.solve_triangular(G, design(m[:, 0], tc, h, L).mean(axis=0), lower=True)
                per_sensor[s] = dict(
                    n=len(m), q=float(a_w @ a_w), T=float(np.sum(X * X)), lev=np.sum(X * X, axis=0),
                    res=residuals(m, coeffs, tc, h, L),
                )
            mw = len(w)
            rss = [float(np.sum(r**2)) for r in per_sensor[reference]["res"]]
            rss_plus = None
            if mw >= L + 4:
                tc2, h2, _, coeffs2 = window_fit(w, L + 2)
                rss_plus = [float(np.sum(r**2)) for r in residuals(w, coeffs2, tc2, h2, L + 2)]
            windows.append(dict(m=mw, L=L, nu=mw - L - 1, rss=rss, rss_plus=rss_plus, sensors=per_sensor))
    rows = []
    for s in order:
        covering = [w for w in windows if s in w["sensors"]]
        if not covering:
            continue
        for p, (name, unit) in enumerate(PARAMS):
            row = dict(sensor=s, parameter=name, unit=unit)
            if s == reference:
                row.update(reference_row(covering, reference, p))
            else:
                row.update(sensor_row(covering, s, p))
            rows.append(row)
    return rows


def reference_row(windows, reference, p):
    x = np.concatenate([w["sensors"][reference]["res"][p] for w in windows])
    lev = np.concatenate([w["sensors"][reference]["lev"] for w in windows])
    row = dict(n=sum(w["m"] for w in windows), windows=len(windows), verdict_cal="reference",
               ad_crit_05=0.752, ad_crit_01=1.035)
    row["bias"] = x.mean()
    row["precision_cal"] = math.sqrt(sum(w["rss"][p] for w in windows) / sum(w["nu"] for w in windows))
    r = x / np.sqrt(1 - lev)
    n = len(r)
    if n >= 8 and r.std(ddof=1) > 0:
        z = np.sort((r - r.mean()) / r.std(ddof=1))
        i = np.arange(1, n + 1)
        terms = (2 * i - 1) * (special.log_ndtr(z) + special.log_ndtr(-z[::-1]))
        a2 = -n - math.fsum(terms) / n
        a2s = a2 * (1 + 0.75 / n + 2.25 / n**2)
        row.update(ad_a2=a2, ad_a2_star=a2s, ad_p=ad_p(a2s), ad_pass=a2s <= 1.035)
    plus = [w for w in windows if w["rss_plus"] is not None and w["rss"][p] > 0]
    row["lof_dof"] = 2 * len(plus)
    if plus:
        x2 = math.fsum((w["m"] - w["L"] - 3) * math.log(w["rss"][p] / w["rss_plus"][p]) for w in plus)
        lp = stats.chi2.sf(x2, 2 * len(plus))
        row.update(lof_x2=x2, lof_p=lp, lof_pass=lp >= 0.01)
    return row


def sensor_row(windows, s, p):
    parts = [w["sensors"][s] for w in windows]
    N = sum(q["n"] for q in parts)
    row = dict(n=N, windows=len(windows), verdict_cal="undetermined")
    if N < 2:
        return row
    x = np.concatenate([q["res"][p] for q in parts])
    mean, s2 = x.mean(), x.var(ddof=1)
    sig2 = np.array([w["rss"][p] / w["nu"] for w in windows])
    nw = np.array([q["n"] for q in parts], dtype=float)
    qw = np.array([q["q"] for q in parts])
    Tw = np.array([q["T"] for q in parts])
    nu = np.array([w["nu"] for w in windows], dtype=float)
    c = nw**2 * qw * sig2 / N**2
    v_own, v_fit = s2 / N, c.sum()
    row["bias"] = mean
    row["precision_cal"] = math.sqrt(max(0.0, s2 - np.sum(sig2 * (Tw - nw**2 * qw / N)) / (N - 1)))
    K = len(windows)
    if K >= 2:
        means = np.array([q["res"][p].mean() for q in parts])
        row["se_windows"] = math.sqrt(K / (K - 1) * np.sum(nw**2 * (means - mean) ** 2) / N**2)
        row["se_windows_dof"] = K - 1
    V = v_own + v_fit
    if V > 0:
        dof = V**2 / (v_own**2 / (N - 1) + np.sum(c**2 / nu))
        se = math.sqrt(V)
        t = mean / se
        t1, t2, q = stats.t.ppf(1 - 0.0005, dof), stats.t.ppf(1 - 0.005, dof), stats.t.ppf(0.975, dof)
        row.update(se_own=math.sqrt(v_own), se_fit=math.sqrt(v_fit), std_error_cal=se,
                   ci95_low_cal=mean - q * se, ci95_high_cal=mean + q * se, t_cal=t, t_cal_dof=dof,
                   t_crit_01=t2, t_crit_001=t1, p_value_cal=2 * stats.t.sf(abs(t), dof))
        row["verdict_cal"] = "biased" if abs(t) > t1 else ("unbiased" if abs(t) <= t2 else "undetermined")
    return row


if __name__ == "__main__":
    args = parse_args(__doc__)
    write_table(COLUMNS, analyze(args.files, args.reference, args.order, args.window))
