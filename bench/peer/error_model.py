"""method §10 error-model table, written independently of Boresight with numpy/scipy.

python3 bench/peer/error_model.py FILES... [--reference R] [--order L] [--window W]
Loading, position correction and tiling come from analyze.py (already cross-checked).
Everything of §10 is done here its own way: finite sums over numpy arrays, the weighted
least squares by SVD (lstsq of the sqrt(w)-weighted design, as method §10.11 suggests),
Schur complements and covariances with explicit inverses, (AᵀA)⁻¹ by inversion rather
than triangular solves. Prints the §10.10 table as CSV on stdout.
"""
import math
import os

import numpy as np
from scipy import stats

from analyze import COLUMNS as RESULTS_COLUMNS
from analyze import correct, covered, load, param_stats, sensors_in_order, parse_args, read_rows, rotation, unwrap, windows_for, write_table

TERMS = ["range_offset", "range_gain", "azimuth_offset", "elevation_offset", "range_rate_offset", "time_bias"]
GAIN, TAU, RRO = 1, 5, 4


def load_rates(paths):
    """(sensor, target) -> {time: range rate or nan}."""
    rates = {}
    for path in paths:
        header, rows = read_rows(path)
        col = {name: i for i, name in enumerate(header)}
        if "time_s" not in col or "range_rate_mps" not in col:
            continue
        stem = os.path.splitext(os.path.basename(path))[0]
        for r in rows:
            sensor = r[col["sensor"]] if "sensor" in col else stem
            target = r[col["target"]] if "target" in col else "1"
            v = r[col["range_rate_mps"]] if col["range_rate_mps"] < len(r) else ""
            rates.setdefault((sensor, target), {})[float(r[col["time_s"]])] = float(v) if v != "" else math.nan
    return rates


def attitude_and_rates(att, t):
    """(h, p, b) in rad by method §2's interpolation, and their slopes (§10.2)."""
    if att is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    ts = att[:, 0]
    n = len(ts)
    if t <= ts[0]:
        a = tuple(np.radians(att[0, 1:]))
    elif t >= ts[-1]:
        a = tuple(np.radians(att[-1, 1:]))
    else:
        i = np.searchsorted(ts, t, side="right") - 1
        f = (t - ts[i]) / (ts[i + 1] - ts[i])
        dh = (att[i + 1, 1] - att[i, 1] + 180.0) % 360.0 - 180.0
        a = (math.radians(att[i, 1] + f * dh), math.radians(att[i, 2] + f * (att[i + 1, 2] - att[i, 2])),
             math.radians(att[i, 3] + f * (att[i + 1, 3] - att[i, 3])))
    if n < 2 or t < ts[0] or t > ts[-1]:
        return a, (0.0, 0.0, 0.0)
    i = min(int(np.searchsorted(ts, t, side="right")) - 1, n - 2)
    dt = ts[i + 1] - ts[i]
    dh = (att[i + 1, 1] - att[i, 1] + 180.0) % 360.0 - 180.0
    return a, (math.radians(dh) / dt, math.radians(att[i + 1, 2] - att[i, 2]) / dt, math.radians(att[i + 1, 3] - att[i, 3]) / dt)


def lever(mounts, att, sensor, t):
    if sensor not in mounts:
        return np.zeros(3), np.zeros(3)
    (h, p, b), (hd, pd, bd) = attitude_and_rates(att, t)
    cb, sb, cp, sp, ch, sh = math.cos(b), math.sin(b), math.cos(p), math.sin(p), math.cos(h), math.sin(h)
    B = np.array([[cb, -sb, 0], [sb, cb, 0], [0, 0, 1]])
    P = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
    H = np.array([[ch, 0, -sh], [0, 1, 0], [sh, 0, ch]])
    dB = np.array([[-sb, -cb, 0], [cb, -sb, 0], [0, 0, 0]])
    dP = np.array([[0, 0, 0], [0, -sp, -cp], [0, cp, -sp]])
    dH = np.array([[-sh, 0, -ch], [0, 0, 0], [ch, 0, -sh]])
    Md = dB @ P @ H * bd + B @ dP @ H * pd + B @ P @ dH * hd
    v = mounts[sensor]
    return v @ rotation(h, p, b), v @ Md


def vander(t, tc, h, L):
    return np.vander((np.asarray(t, dtype=float) - tc) / h, L + 1, increasing=True)


def dvander(t, tc, h, L):
    """Rows φ'(u) = (0, 1, 2u, ..., L u^(L-1)) (not divided by h)."""
    u = (np.asarray(t, dtype=float) - tc) / h
    out = np.zeros((len(u), L + 1))
    for j in range(1, L + 1):
        out[:, j] = j * u ** (j - 1)
    return out


def chol_fit(A, y):
    G = np.linalg.cholesky(A.T @ A)
    return np.linalg.solve(G.T, np.linalg.solve(G, A.T @ y))


def state_vectors(r, az, el, azd, eld):
    e_r = np.stack([np.cos(el) * np.sin(az), np.sin(el), np.cos(el) * np.cos(az)], axis=1)
    e_t = np.stack([np.cos(az), np.zeros_like(az), -np.sin(az)], axis=1)
    e_p = np.stack([-np.sin(el) * np.sin(az), np.cos(el), -np.sin(el) * np.cos(az)], axis=1)
    vperp = (r * np.cos(el) * azd)[:, None] * e_t + (r * eld)[:, None] * e_p
    return e_r, vperp


def analyze(paths, reference=None, L=7, W=40):
    tracks, mounts, att = load(paths)
    data = correct(tracks, mounts, att)
    rates = load_rates(paths)
    reference, sensors = sensors_in_order(data, reference)
    has_rates = any(any(not math.isnan(v) for v in d.values()) for d in rates.values())
    targets = sorted({t for s, t in data if s == reference}, key=lambda t: t.encode())
    plan = []
    for target in targets:
        ref = data[(reference, target)]
        for a, b in windows_for(ref[:, 0], W, L):
            plan.append((target, ref[a : b + 1]))
    rate_of = lambda s, target, t: rates.get((s, target), {}).get(float(t), math.nan)
    fitted = has_rates and all(not math.isnan(rate_of(reference, tg, t)) for tg, w in plan for t in w[:, 0])
    per_sensor = {s: [] for s in sensors}  # list of per-window dicts, the reference's too
    windows = []
    for wi, (target, w) in enumerate(plan):
        tc, h = (w[0, 0] + w[-1, 0]) / 2, (w[-1, 0] - w[0, 0]) / 2
        A = vander(w[:, 0], tc, h, L)
        cr, ca, ce = chol_fit(A, w[:, 1]), chol_fit(A, unwrap(w[:, 2])), chol_fit(A, w[:, 3])
        nu = len(w) - L - 1
        inv_ata = np.linalg.inv(A.T @ A)

        def fit_at(t):
            V, D = vander(t, tc, h, L), dvander(t, tc, h, L) / h
            return V @ cr, V @ ca, V @ ce, D @ cr, D @ ca, D @ ce

        def resid(m, c):
            V = vander(m[:, 0], tc, h, L)
            da = m[:, 2] - V @ c[1]
            da = da - 2 * math.pi * np.ceil((da - math.pi) / (2 * math.pi))
            return m[:, 1] - V @ c[0], np.degrees(da), np.degrees(m[:, 3] - V @ c[2])

        rref = resid(w, (cr, ca, ce))
        sig2 = [float(np.sum(x**2)) / nu for x in rref]
        crho, sig2_rho = None, 0.0
        if fitted:
            r, az, el, rd, azd, eld = fit_at(w[:, 0])
            e_r, vperp = state_vectors(r, az, el, azd, eld)
            rho = []
            for k, t in enumerate(w[:, 0]):
                o, od = lever(mounts, att, reference, t)
                d = r[k] * e_r[k] - o
                u = d / np.linalg.norm(d)
                rho.append((rate_of(reference, target, t) + u @ od - u @ vperp[k]) / (u @ e_r[k]))
            rho = np.array(rho)
            crho = chol_fit(A, rho)
            sig2_rho = float(np.sum((rho - A @ crho) ** 2)) / nu
        windows.append(dict(nu=nu, inv_ata=inv_ata, sig2=sig2 + [sig2_rho], L=L))
        for s in per_sensor:
            m = covered(data, s, target, w)
            if m is None:
                continue
            t = m[:, 0]
            r, az, el, rd, azd, eld = fit_at(t)
            xr, xa, xe = resid(m, (cr, ca, ce))
            V, D = vander(t, tc, h, L), dvander(t, tc, h, L)
            G = np.linalg.cholesky(A.T @ A)
            psi = np.sum(np.linalg.solve(G, V.T) ** 2, axis=0)
            psid = np.sum(np.linalg.solve(G, D.T) ** 2, axis=0) / h**2
            rho_hat = V @ crho if fitted else rd
            rho_slope = (D @ crho) / h if fitted else None
            e_r, vperp = state_vectors(r, az, el, azd, eld)
            rr, along = [], []
            for k in range(len(t)):
                o, od = lever(mounts, att, s, t[k])
                d = r[k] * e_r[k] - o
                u = d / np.linalg.norm(d)
                along.append(u @ e_r[k])
                meas = rate_of(s, target, t[k]) if has_rates else math.nan
                rr.append(meas - u @ (rho_hat[k] * e_r[k] + vperp[k] - od))
            per_sensor[s].append(dict(window=wi, h=h, t=t, r=r, rho=rho_hat, rho_slope=rho_slope, azd=np.degrees(azd),
                                      eld=np.degrees(eld), xi=[xr, xa, xe, np.array(rr)], V=V, D=D, psi=psi, psid=psid,
                                      along=np.array(along)))
    rows = []
    for s in sorted(per_sensor, key=lambda x: x.encode()):
        parts = per_sensor[s]
        if not parts or s == reference:
            continue
        rows.append(sensor_row(s, parts, windows, fitted))
    return rows, rate_rows(per_sensor, reference, fitted)


def rate_rows(per_sensor, reference, fitted):
    """method §10.4 range_rate rows, reference first then name order."""
    def values(s):
        v = np.concatenate([p["xi"][3] for p in per_sensor[s]]) if per_sensor[s] else np.array([])
        return v[~np.isnan(v)]
    ref = values(reference)
    out = []
    for s in [reference] + sorted([x for x in per_sensor if x != reference], key=lambda x: x.encode()):
        x = values(s)
        if len(x) == 0:
            continue
        if s == reference:
            row = param_stats(x, None)
        elif fitted:
            row = param_stats(x, ref)
        else:
            row = param_stats(x, None)
            row["verdict"] = "undetermined"
            if len(x) >= 2 and x.std(ddof=1) > 0:
                nu = len(x) - 1
                t = x.mean() / (x.std(ddof=1) / math.sqrt(len(x)))
                t1, t2 = stats.t.ppf(1 - 0.0005, nu), stats.t.ppf(1 - 0.005, nu)
                row.update(t=t, t_dof=nu, t_crit_01=t2, t_crit_001=t1, p_value=2 * stats.t.sf(abs(t), nu))
                row["verdict"] = "biased" if abs(t) > t1 else ("unbiased" if abs(t) <= t2 else "undetermined")
        row.update(sensor=s, parameter="range_rate", unit="m/s")
        out.append(row)
    return out


def sensor_row(s, parts, windows, fitted):
    n = sum(len(p["t"]) for p in parts)
    all_rr = np.concatenate([p["xi"][3] for p in parts])
    n_rr = int(np.sum(~np.isnan(all_rr)))
    row = dict(sensor=s, n=n, n_range_rate=n_rr, windows=len(parts))
    prec = [np.concatenate([p["xi"][k] for p in parts]).std(ddof=1) for k in range(3)]
    rr_vals = all_rr[~np.isnan(all_rr)]
    prec_rr = rr_vals.std(ddof=1) if len(rr_vals) >= 2 else 0.0
    if n < 4 or min(prec) <= 0:
        return row
    with_rr = n_rr >= 3 and prec_rr > 0
    eqs = []  # (kind, window, x[6], xi, v_gain, v_tau, quantity, g)
    for p in parts:
        sig2 = windows[p["window"]]["sig2"]
        for k in range(len(p["t"])):
            x = np.zeros(6); x[0] = 1; x[1] = 1e-6 * p["r"][k]; x[5] = -p["rho"][k]
            vt = sig2[3] * p["psi"][k] if fitted else sig2[0] * p["psid"][k]
            eqs.append((0, p["window"], x, p["xi"][0][k], 1e-12 * sig2[0] * p["psi"][k], vt, 0, p["V"][k]))
            x = np.zeros(6); x[2] = 1; x[5] = -p["azd"][k]
            eqs.append((1, p["window"], x, p["xi"][1][k], 0.0, sig2[1] * p["psid"][k], 1, p["V"][k]))
            x = np.zeros(6); x[3] = 1; x[5] = -p["eld"][k]
            eqs.append((2, p["window"], x, p["xi"][2][k], 0.0, sig2[2] * p["psid"][k], 2, p["V"][k]))
            if with_rr and not math.isnan(p["xi"][3][k]):
                x = np.zeros(6); x[4] = 1
                if fitted:
                    x[5] = -p["rho_slope"][k]
                    eqs.append((3, p["window"], x, p["xi"][3][k], 0.0, sig2[3] * p["psid"][k], 3, p["along"][k] * p["V"][k]))
                else:
                    eqs.append((3, p["window"], x, p["xi"][3][k], 0.0, 0.0, 0, p["along"][k] * p["D"][k] / p["h"]))
    kind = np.array([e[0] for e in eqs]); X = np.array([e[2] for e in eqs]); xi = np.array([e[3] for e in eqs])
    vg = np.array([e[4] for e in eqs]); vt = np.array([e[5] for e in eqs])
    kept = [True] * 6
    kept[4] = with_rr
    w1 = np.array([1 / prec[0] ** 2, 1 / prec[1] ** 2, 1 / prec[2] ** 2, 1 / prec_rr**2 if with_rr else 0.0])
    idents, dropped = {}, []
    while True:
        K = [j for j in range(6) if kept[j]]
        N = (X[:, K] * w1[kind][:, None]).T @ X[:, K]
        cand = []
        for j in (GAIN, TAU):
            if not kept[j]:
                continue
            a = K.index(j)
            o = [b for b in range(len(K)) if b != a]
            S = N[a, a] - N[a, o] @ np.linalg.inv(N[np.ix_(o, o)]) @ N[o, a]
            E = float(np.sum(w1[kind] * (vt if j == TAU else vg)))
            iota = S / max(10 * E, 0.01 * N[a, a])
            idents[j] = iota
            cand.append((iota, 0 if j == GAIN else 1, j, 10 * E >= 0.01 * N[a, a]))
        if not cand:
            break
        iota, _, j, noise = min(cand)
        if iota >= 1:
            break
        kept[j] = False
        why = ("rates nearly constant" if j == TAU else "range spread too small") + (" (within reference-fit noise)" if noise else " (collinear with the other terms)")
        dropped.append((TERMS[j], why))
    K = [j for j in range(6) if kept[j]]
    tau_rr = fitted and kept[TAU]
    kp = [sum(kept[j] for j in (0, 1, 5)), sum(kept[j] for j in (2, 5)), sum(kept[j] for j in (3, 5)),
          (kept[4] + (1 if tau_rr else 0)) if with_rr else 0]

    def wls(wk):
        sw = np.sqrt(wk[kind])
        beta = np.linalg.lstsq(X[:, K] * sw[:, None], xi * sw, rcond=None)[0]
        e = xi - X[:, K] @ beta
        s2 = np.array([np.sum(e[kind == p] ** 2) / (np.sum(kind == p) - kp[p]) if np.sum(kind == p) else 0.0 for p in range(4)])
        return beta, s2

    _, s2 = wls(w1)
    used = [p for p in range(4) if np.sum(kind == p)]
    if any(s2[p] <= 0 for p in used):
        return row
    w2 = np.array([1 / s2[p] if p in used else 0.0 for p in range(4)])
    beta, s2 = wls(w2)
    N = (X[:, K] * w2[kind][:, None]).T @ X[:, K]
    Ni = np.linalg.inv(N)
    parts_v = []
    for p in used:
        Xp = X[kind == p][:, K]
        parts_v.append((Ni @ (w2[p] ** 2 * s2[p] * Xp.T @ Xp) @ Ni, np.sum(kind == p) - kp[p]))
    for wi, win in enumerate(windows):
        for q in range(4):
            sel = [i for i, e in enumerate(eqs) if e[1] == wi and e[6] == q]
            if not sel or win["sig2"][q] == 0:
                continue
            M = sum(w2[eqs[i][0]] * np.outer(X[i, K], eqs[i][7]) for i in sel)
            F = win["sig2"][q] * M @ win["inv_ata"] @ M.T
            parts_v.append((Ni @ F @ Ni, win["nu"]))
    Vt = sum(m for m, _ in parts_v)
    for a, j in enumerate(K):
        name = TERMS[j]
        row[name] = beta[a]
        v = Vt[a, a]
        if v <= 0:
            row[name + "_verdict"] = "undetermined"
            continue
        den = sum(m[a, a] ** 2 / d for m, d in parts_v)
        nu = v * v / den if den > 0 else math.inf
        se = math.sqrt(v)
        t = beta[a] / se
        q, t1, t2 = stats.t.ppf(0.975, nu), stats.t.ppf(1 - 0.0005, nu), stats.t.ppf(1 - 0.005, nu)
        row.update({name + "_se": se, name + "_dof": nu, name + "_ci95_low": beta[a] - q * se, name + "_ci95_high": beta[a] + q * se,
                    name + "_t": t, name + "_p": 2 * stats.t.sf(abs(t), nu)})
        row[name + "_verdict"] = "biased" if abs(t) > t1 else ("unbiased" if abs(t) <= t2 else "undetermined")
    for p, col in enumerate(["sigma_range", "sigma_azimuth", "sigma_elevation", "sigma_range_rate"]):
        if p in used:
            row[col] = math.sqrt(s2[p])
    if TAU in idents:
        row["time_bias_ident"] = idents[TAU]
    if GAIN in idents:
        row["range_gain_ident"] = idents[GAIN]
    row["dropped"] = ";".join(d[0] for d in dropped)
    row["dropped_why"] = "; ".join(f"{d[0]}: {d[1]}" for d in dropped)
    return row


COLUMNS = ["sensor", "n", "n_range_rate", "windows", "excluded"] + [
    t + s for t in TERMS for s in ["", "_se", "_dof", "_ci95_low", "_ci95_high", "_t", "_p", "_verdict"]
] + ["sigma_range", "sigma_azimuth", "sigma_elevation", "sigma_range_rate", "time_bias_ident", "range_gain_ident", "dropped", "dropped_why"]


if __name__ == "__main__":
    args = parse_args(__doc__, [("--range-rate-rows", "print the §10.4 range_rate results rows instead")])
    table, rate_table = analyze(args.files, args.reference, args.order, args.window)
    if args.range_rate_rows:
        write_table(RESULTS_COLUMNS, rate_table)
    else:
        write_table(COLUMNS, table)
