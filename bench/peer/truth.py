"""method §11.1-11.3 written independently of Boresight, in plain Python (no numpy):
truth rows (WGS-84) placed in the ship frame through the ownship's GNSS antenna, the
ship's attitude and the `gnss` lever arm, on the clock of §11.1.

python3 bench/peer/truth.py TRUTH OWNSHIP ATTITUDE SENSORS > truth-tracks.csv

Writes sensor,target,time_s,range_m,azimuth_deg,elevation_deg per truth row inside
the ownship span, sorted by sensor, target and time. Times are `time_utc` (RFC 3339)
in every file. The antenna's offset is *added* to the east-north-up vector (method §11.3 writes a minus, which contradicts §2's rule that a sensor's offset is added to
take its measurement to the ship's reference point; see the README).
"""

import csv
import datetime
import math
import sys

A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)


def utc_ns(text):
    """RFC 3339 to integer nanoseconds since 1970, by hand (no library's calendar)."""
    date, clock = text[:10], text[11:]
    year, month, day = (int(x) for x in date.split("-"))
    if clock.endswith(("Z", "z")):
        offset_s, clock = 0, clock[:-1]
    else:
        sign = 1 if clock[-6] == "+" else -1
        offset_s = sign * (int(clock[-5:-3]) * 3600 + int(clock[-2:]) * 60)
        clock = clock[:-6]
    hms, _, fraction = clock.partition(".")
    h, m, s = (int(x) for x in hms.split(":"))
    days = datetime.date(year, month, day).toordinal() - datetime.date(1970, 1, 1).toordinal()
    seconds = days * 86400 + h * 3600 + m * 60 + s - offset_s
    return seconds * 10**9 + int((fraction + "000000000")[:9] or "0")


def rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))
        return [{k.strip().lower(): v.strip() for k, v in row.items()} for row in reader]


def ecef(lat_deg, lon_deg, h):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
    return ((n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon), (n * (1.0 - E2) + h) * math.sin(lat))


def wrap180(d):
    d = math.fmod(d, 360.0)
    if d > 180.0:
        d -= 360.0
    elif d <= -180.0:
        d += 360.0
    return d


def interpolate(samples, t, angle_index=None):
    """Linear interpolation of tuples (t, values...); values at angle_index along the
    shorter arc. None outside the span unless clamp."""
    if t < samples[0][0] or t > samples[-1][0]:
        return None
    lo, hi = 0, len(samples) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if samples[mid][0] <= t:
            lo = mid
        else:
            hi = mid
    a, b = samples[lo], samples[hi]
    if t == a[0] or hi == lo:
        return a[1:]
    if t == b[0]:
        return b[1:]
    w = (t - a[0]) / (b[0] - a[0])
    out = []
    for k in range(1, len(a)):
        step = b[k] - a[k]
        if angle_index is not None and k in angle_index:
            step = wrap180(step)
        out.append(a[k] + step * w)
    return tuple(out)


def attitude_at(samples, t):
    if not samples:
        return (0.0, 0.0, 0.0)
    if t <= samples[0][0]:
        return samples[0][1:]
    if t >= samples[-1][0]:
        return samples[-1][1:]
    return interpolate(samples, t, angle_index={1})


def body_to_level(v, heading_deg, pitch_deg, roll_deg):
    """o = v · B · P · H (row vector), method §2."""
    h, p, b = math.radians(heading_deg), math.radians(pitch_deg), math.radians(roll_deg)
    B = [[math.cos(b), -math.sin(b), 0.0], [math.sin(b), math.cos(b), 0.0], [0.0, 0.0, 1.0]]
    P = [[1.0, 0.0, 0.0], [0.0, math.cos(p), -math.sin(p)], [0.0, math.sin(p), math.cos(p)]]
    H = [[math.cos(h), 0.0, -math.sin(h)], [0.0, 1.0, 0.0], [math.sin(h), 0.0, math.cos(h)]]
    row = v
    for M in (B, P, H):
        row = [sum(row[i] * M[i][j] for i in range(3)) for j in range(3)]
    return row


def main(truth_path, ownship_path, attitude_path, sensors_path):
    truth = rows(truth_path)
    epoch_s = min(utc_ns(r["time_utc"]) // 10**9 for r in truth)

    def clock(text):
        return (utc_ns(text) - epoch_s * 10**9) / 1e9

    ship = sorted(
        (clock(r["time_utc"]), float(r["ship_lat_deg"]), float(r["ship_lon_deg"]), float(r.get("ship_alt_m") or float(r["ship_alt_ft"]) * 0.3048))
        for r in rows(ownship_path)
    )
    attitude = sorted(
        (clock(r["time_utc"]), float(r["heading_deg"]), float(r["pitch_deg"]), float(r["roll_deg"]))
        for r in rows(attitude_path)
    )
    gnss = next(([float(r["x_m"]), float(r["y_m"]), float(r["z_m"])] for r in rows(sensors_path) if r["sensor"] == "gnss"), [0.0, 0.0, 0.0])
    out = []
    for r in truth:
        t = clock(r["time_utc"])
        antenna = interpolate(ship, t, angle_index={2})
        if antenna is None:
            continue
        lat0, lon0, h0 = antenna
        height = float(r["alt_m"]) if r.get("alt_m") else float(r["alt_ft"]) * 0.3048
        a = ecef(lat0, lon0, h0)
        q = ecef(float(r["lat_deg"]), float(r["lon_deg"]), height)
        d = [q[i] - a[i] for i in range(3)]
        sl, cl = math.sin(math.radians(lat0)), math.cos(math.radians(lat0))
        so, co = math.sin(math.radians(lon0)), math.cos(math.radians(lon0))
        east = -so * d[0] + co * d[1]
        north = -sl * co * d[0] - sl * so * d[1] + cl * d[2]
        up = cl * co * d[0] + cl * so * d[1] + sl * d[2]
        o = body_to_level(gnss, *attitude_at(attitude, t))
        x, y, z = east + o[0], up + o[1], north + o[2]
        rng = math.sqrt(x * x + y * y + z * z)
        az = math.degrees(math.atan2(x, z)) % 360.0
        el = math.degrees(math.atan2(y, math.hypot(x, z)))
        out.append((r.get("sensor") or "truth", r.get("target") or "1", t, rng, az, el))
    out.sort(key=lambda row: (row[0], row[1], row[2]))
    writer = csv.writer(sys.stdout, lineterminator="\n")
    writer.writerow(["sensor", "target", "time_s", "range_m", "azimuth_deg", "elevation_deg"])
    for row in out:
        writer.writerow([row[0], row[1]] + [repr(v) for v in row[2:]])


if __name__ == "__main__":
    main(*sys.argv[1:5])
