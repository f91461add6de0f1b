//! method §11.2–11.3: geodetic truth in the ship frame. WGS-84 latitude, longitude and
//! height to ECEF, the difference to the ship's GNSS antenna in east-north-up, and the
//! antenna's lever arm taken out, so a truth row becomes an ordinary measurement.

use crate::geometry::{
    Attitude, CorrectedTrial, Vec3, attitude_at, cartesian_from_polar, offset_in_inertial,
    polar_from_cartesian, wrap_degrees_180,
};
pub use crate::trial::GeodeticPosition;
use crate::trial::{OwnshipSample, Sample};

/// WGS-84 semi-major axis, m.
pub(crate) const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub(crate) const WGS84_F: f64 = 1.0 / 298.257_223_563;

fn eccentricity_squared() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Earth-centred, Earth-fixed coordinates (X, Y, Z) in metres.
#[must_use]
pub fn ecef_from_geodetic(p: GeodeticPosition) -> Vec3 {
    let e2 = eccentricity_squared();
    let (sin_lat, cos_lat) = p.latitude_deg.to_radians().sin_cos();
    let (sin_lon, cos_lon) = p.longitude_deg.to_radians().sin_cos();
    let n = WGS84_A / (1.0 - e2 * sin_lat * sin_lat).sqrt();
    [
        (n + p.height_m) * cos_lat * cos_lon,
        (n + p.height_m) * cos_lat * sin_lon,
        (n * (1.0 - e2) + p.height_m) * sin_lat,
    ]
}

/// The inverse of [`ecef_from_geodetic`] by fixed-point iteration on the latitude
/// (converges to 1e-12 rad in a handful of steps away from the Earth's centre).
#[must_use]
pub(crate) fn geodetic_from_ecef(q: Vec3) -> GeodeticPosition {
    let e2 = eccentricity_squared();
    let [x, y, z] = q;
    let p = x.hypot(y);
    let mut latitude = z.atan2(p * (1.0 - e2));
    let mut height = 0.0;
    for _ in 0..20 {
        let sin_lat = latitude.sin();
        let n = WGS84_A / (1.0 - e2 * sin_lat * sin_lat).sqrt();
        height = p / latitude.cos() - n;
        let next = z.atan2(p * (1.0 - e2 * n / (n + height)));
        let converged = (next - latitude).abs() < 1e-15;
        latitude = next;
        if converged {
            break;
        }
    }
    GeodeticPosition {
        latitude_deg: latitude.to_degrees(),
        longitude_deg: y.atan2(x).to_degrees(),
        height_m: height,
    }
}

/// method §11.3 step 3: an ECEF difference `d` in east, north, up at (φ₀, λ₀).
#[must_use]
pub fn enu_from_ecef_difference(d: Vec3, at: GeodeticPosition) -> [f64; 3] {
    let (sin_lat, cos_lat) = at.latitude_deg.to_radians().sin_cos();
    let (sin_lon, cos_lon) = at.longitude_deg.to_radians().sin_cos();
    let [dx, dy, dz] = d;
    [
        -sin_lon * dx + cos_lon * dy,
        -sin_lat * cos_lon * dx - sin_lat * sin_lon * dy + cos_lat * dz,
        cos_lat * cos_lon * dx + cos_lat * sin_lon * dy + sin_lat * dz,
    ]
}

/// The inverse of [`enu_from_ecef_difference`]: east, north, up at `at` as an ECEF
/// difference (the rotation's transpose).
#[must_use]
pub(crate) fn ecef_difference_from_enu(enu: [f64; 3], at: GeodeticPosition) -> Vec3 {
    let (sin_lat, cos_lat) = at.latitude_deg.to_radians().sin_cos();
    let (sin_lon, cos_lon) = at.longitude_deg.to_radians().sin_cos();
    let [e, n, u] = enu;
    [
        -sin_lon * e - sin_lat * cos_lon * n + cos_lat * cos_lon * u,
        cos_lon * e - sin_lat * sin_lon * n + cos_lat * sin_lon * u,
        cos_lat * n + sin_lat * u,
    ]
}

/// The point `enu` metres east, north and up of `origin`.
#[must_use]
pub fn offset_geodetic(origin: GeodeticPosition, enu: [f64; 3]) -> GeodeticPosition {
    let o = ecef_from_geodetic(origin);
    let d = ecef_difference_from_enu(enu, origin);
    geodetic_from_ecef([o[0] + d[0], o[1] + d[1], o[2] + d[2]])
}

/// method §11.3 step 1: the antenna at `time_s`, interpolated linearly between the two
/// neighbouring ownship samples (longitude along the shorter way round); `None`
/// outside the ownship's span.
#[must_use]
pub fn antenna_at(ownship: &[OwnshipSample], time_s: f64) -> Option<GeodeticPosition> {
    let first = ownship.first()?;
    let last = ownship.last()?;
    if time_s < first.time_s || time_s > last.time_s {
        return None;
    }
    let i = ownship.partition_point(|s| s.time_s <= time_s);
    if i == 0 {
        return Some(first.position);
    }
    let before = &ownship[i - 1];
    if before.time_s == time_s || i == ownship.len() {
        return Some(before.position);
    }
    let after = &ownship[i];
    let w = (time_s - before.time_s) / (after.time_s - before.time_s);
    let (a, b) = (before.position, after.position);
    let longitude_step = wrap_degrees_180(b.longitude_deg - a.longitude_deg);
    Some(GeodeticPosition {
        latitude_deg: a.latitude_deg + (b.latitude_deg - a.latitude_deg) * w,
        longitude_deg: a.longitude_deg + longitude_step * w,
        height_m: a.height_m + (b.height_m - a.height_m) * w,
    })
}

/// method §11.3 steps 1–4: a truth position as a measurement from the ship's reference
/// point (x east, y up, z north); `None` outside the ownship's span.
///
/// method §11.3 writes q = ENU − o_g. That contradicts §2, where a sensor's offset o is
/// *added* to take its measurement to the reference point. The antenna is o_g from the
/// reference point, so the target is ENU + o_g from it, and that is used here.
#[must_use]
pub fn truth_measurement(
    ownship: &[OwnshipSample],
    time_s: f64,
    target: GeodeticPosition,
    attitude: Attitude,
    antenna_mount_body: Vec3,
) -> Option<Sample> {
    let antenna = antenna_at(ownship, time_s)?;
    let a = ecef_from_geodetic(antenna);
    let t = ecef_from_geodetic(target);
    let [east, north, up] = enu_from_ecef_difference([t[0] - a[0], t[1] - a[1], t[2] - a[2]], antenna);
    let o = offset_in_inertial(antenna_mount_body, attitude);
    let (range_m, azimuth_rad, elevation_rad) = polar_from_cartesian([
        east + ANTENNA_SIGN * o[0],
        up + ANTENNA_SIGN * o[1],
        north + ANTENNA_SIGN * o[2],
    ]);
    Some(Sample {
        time_s,
        range_m,
        azimuth_rad,
        elevation_rad,
        range_rate_mps: f64::NAN,
    })
}

/// The trial seen from above on the map: east and north of the first ownship position,
/// in metres, for the ship's own track and every corrected measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct GeographicPlan {
    pub origin: GeodeticPosition,
    /// The antenna's track.
    pub ship: Vec<[f64; 2]>,
    /// (sensor, target, points) per series, measurements outside the ownship span left out.
    pub series: Vec<(String, String, Vec<[f64; 2]>)>,
}

impl GeographicPlan {
    /// `None` without an ownship series.
    #[must_use]
    pub fn of(corrected: &CorrectedTrial) -> Option<Self> {
        let trial = &corrected.trial;
        let origin = trial.ownship.first()?.position;
        let o = ecef_from_geodetic(origin);
        let east_north = |p: GeodeticPosition| {
            let q = ecef_from_geodetic(p);
            let [e, n, _] = enu_from_ecef_difference([q[0] - o[0], q[1] - o[1], q[2] - o[2]], origin);
            [e, n]
        };
        let ship = trial.ownship.iter().map(|s| east_north(s.position)).collect();
        let mount = trial.antenna_mount.unwrap_or([0.0; 3]);
        let series = corrected
            .series()
            .iter()
            .map(|s| {
                let points = s
                    .samples
                    .iter()
                    .filter_map(|m| {
                        let antenna = east_north(antenna_at(&trial.ownship, m.time_s)?);
                        let (attitude, _) = attitude_at(&trial.attitude, m.time_s);
                        let arm = offset_in_inertial(mount, attitude);
                        let q = cartesian_from_polar(m.range_m, m.azimuth_rad, m.elevation_rad);
                        // The reference point is the antenna less its arm; x east, z north.
                        Some([antenna[0] - arm[0] + q[0], antenna[1] - arm[2] + q[2]])
                    })
                    .collect();
                (s.sensor.clone(), s.target.clone(), points)
            })
            .collect();
        Some(GeographicPlan { origin, ship, series })
    }

    /// Latitude and longitude (degrees) of a point east and north of the origin.
    #[must_use]
    pub fn latitude_longitude(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        let p = offset_geodetic(self.origin, [east_m, north_m, 0.0]);
        (p.latitude_deg, p.longitude_deg)
    }
}

/// +1: the antenna's offset is added (see [`truth_measurement`]); method §11.3 as written
/// would be −1.
const ANTENNA_SIGN: f64 = 1.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;

    fn at(latitude_deg: f64, longitude_deg: f64, height_m: f64) -> GeodeticPosition {
        GeodeticPosition {
            latitude_deg,
            longitude_deg,
            height_m,
        }
    }

    #[test]
    fn ecef_matches_published_values() {
        // brahe documentation, "Geodetic transformations" (duncaneddy.github.io/brahe):
        // lon -122.4194°, lat 37.7749°, alt 16 m -> (-2706181.627, -4261070.165,
        // 3885735.291) m.
        let q = ecef_from_geodetic(at(37.7749, -122.4194, 16.0));
        for (got, published) in q.iter().zip([-2_706_181.627, -4_261_070.165, 3_885_735.291]) {
            assert!(within(*got, published, 1e-3), "{got} vs {published}");
        }
        // On the equator at Greenwich the point is a from the centre; at the pole it is
        // b = a(1 − f) (WGS-84 defining constants).
        assert_eq!(ecef_from_geodetic(at(0.0, 0.0, 0.0)), [WGS84_A, 0.0, 0.0]);
        let pole = ecef_from_geodetic(at(90.0, 0.0, 0.0));
        assert!(within(pole[2], 6_356_752.314_245, 1e-6), "{}", pole[2]);
    }

    #[test]
    fn geodetic_to_ecef_and_back_is_the_identity() {
        for p in [
            at(37.7749, -122.4194, 16.0),
            at(-33.9, 151.2, 9000.0),
            at(89.9, 10.0, -50.0),
            at(0.0, 179.999, 0.0),
        ] {
            let back = geodetic_from_ecef(ecef_from_geodetic(p));
            assert!(within(back.latitude_deg, p.latitude_deg, 1e-11), "{back:?}");
            assert!(within(back.longitude_deg, p.longitude_deg, 1e-11), "{back:?}");
            assert!(within(back.height_m, p.height_m, 1e-6), "{back:?}");
        }
    }

    #[test]
    fn enu_and_back_is_the_identity() {
        let origin = at(43.0, 6.0, 30.0);
        let p = offset_geodetic(origin, [1200.0, -3400.0, 900.0]);
        let (a, b) = (ecef_from_geodetic(origin), ecef_from_geodetic(p));
        let enu = enu_from_ecef_difference([b[0] - a[0], b[1] - a[1], b[2] - a[2]], origin);
        for (got, want) in enu.iter().zip([1200.0, -3400.0, 900.0]) {
            assert!(within(*got, want, 1e-6), "{enu:?}");
        }
    }

    #[test]
    fn east_north_up_point_the_right_way() {
        let origin = at(45.0, 10.0, 0.0);
        let o = ecef_from_geodetic(origin);
        let enu = |p: GeodeticPosition| {
            let q = ecef_from_geodetic(p);
            enu_from_ecef_difference([q[0] - o[0], q[1] - o[1], q[2] - o[2]], origin)
        };
        let north = enu(at(45.001, 10.0, 0.0));
        assert!(north[1] > 110.0 && north[0].abs() < 1e-6, "{north:?}");
        let east = enu(at(45.0, 10.001, 0.0));
        assert!(east[0] > 78.0 && east[1].abs() < 0.01, "{east:?}");
        let up = enu(at(45.0, 10.0, 100.0));
        assert!(within(up[2], 100.0, 1e-6), "{up:?}");
    }

    fn ship(at_s: &[(f64, f64, f64)]) -> Vec<OwnshipSample> {
        at_s.iter()
            .map(|&(time_s, latitude_deg, longitude_deg)| OwnshipSample {
                time_s,
                position: at(latitude_deg, longitude_deg, 20.0),
            })
            .collect()
    }

    #[test]
    fn the_antenna_is_interpolated_across_the_date_line_and_not_extrapolated() {
        let track = ship(&[(0.0, 10.0, 179.0), (10.0, 11.0, -179.0)]);
        let mid = antenna_at(&track, 5.0).unwrap();
        assert!(within(mid.latitude_deg, 10.5, 1e-12));
        assert!(within(mid.longitude_deg, 180.0, 1e-12), "{}", mid.longitude_deg);
        assert_eq!(antenna_at(&track, 10.0).unwrap().longitude_deg, -179.0);
        assert!(antenna_at(&track, 10.5).is_none());
        assert!(antenna_at(&track, -0.1).is_none());
    }

    #[test]
    fn the_antenna_lever_arm_follows_the_section_2_checks() {
        // A target straight above the antenna; the antenna 30 m forward on a ship
        // heading east (90°): the antenna is 30 m east of the reference point, so the
        // target is 30 m east of it too.
        let track = ship(&[(0.0, 45.0, 10.0), (10.0, 45.0, 10.0)]);
        let above = at(45.0, 10.0, 1020.0);
        let heading_east = Attitude {
            heading_rad: 90f64.to_radians(),
            pitch_rad: 0.0,
            roll_rad: 0.0,
        };
        let m = truth_measurement(&track, 5.0, above, heading_east, [0.0, 0.0, 30.0]).unwrap();
        let q = cartesian_from_polar(m.range_m, m.azimuth_rad, m.elevation_rad);
        assert!(within(q[0], 30.0, 1e-6) && q[2].abs() < 1e-6, "{q:?}");
        assert!(within(q[1], 1000.0, 1e-6), "{q:?}");
        // Starboard on a ship heading east is south: a starboard antenna puts the
        // target north of nothing but south of the reference point by the arm.
        let m = truth_measurement(&track, 5.0, above, heading_east, [10.0, 0.0, 0.0]).unwrap();
        let q = cartesian_from_polar(m.range_m, m.azimuth_rad, m.elevation_rad);
        assert!((q[2] + 10.0).abs() < 1e-6 && q[0].abs() < 1e-6, "{q:?}");
        // Positive roll sinks the starboard side: an antenna 10 m to starboard is lower.
        let rolled = Attitude {
            heading_rad: 0.0,
            pitch_rad: 0.0,
            roll_rad: 10f64.to_radians(),
        };
        let m = truth_measurement(&track, 5.0, above, rolled, [10.0, 0.0, 0.0]).unwrap();
        let q = cartesian_from_polar(m.range_m, m.azimuth_rad, m.elevation_rad);
        assert!(
            within(q[1], 1000.0 - 10.0 * 10f64.to_radians().sin(), 1e-6),
            "{q:?}"
        );
    }
}
