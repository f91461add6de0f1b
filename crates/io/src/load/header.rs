//! File-kind detection from the header row (method §1, §10.1, §11.1 time formats, §11.2
//! geodetic kinds, §11.4 units and delimiters).

use crate::time_style::TimeStyle;
use boresight_core::error::LoadError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeUnit {
    Metres,
    Kilometres,
    NauticalMiles,
    Feet,
}

impl RangeUnit {
    /// Metres in one unit (method §1, §11.4: 1 nmi = 1852 m, 1 ft = 0.3048 m exactly).
    #[must_use]
    pub fn metres(self) -> f64 {
        match self {
            RangeUnit::Metres => 1.0,
            RangeUnit::Kilometres => 1000.0,
            RangeUnit::NauticalMiles => 1852.0,
            RangeUnit::Feet => 0.3048,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    Degrees,
    Radians,
    /// NATO mils, 6400 to the turn (method §11.4).
    Mils,
}

impl AngleUnit {
    #[must_use]
    pub fn to_radians(self, value: f64) -> f64 {
        match self {
            AngleUnit::Degrees => value.to_radians(),
            AngleUnit::Radians => value,
            AngleUnit::Mils => value * std::f64::consts::TAU / 6400.0,
        }
    }
}

/// How a file gives its times (method §1, §11.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeFormat {
    /// `time_s`: seconds on the trial's own clock.
    Relative,
    /// `time_utc`: RFC 3339.
    Utc,
    /// `time_unix_s`: seconds since 1970-01-01T00:00:00Z.
    Unix,
}

impl TimeFormat {
    #[must_use]
    pub fn is_absolute(self) -> bool {
        self != TimeFormat::Relative
    }
}

/// The time column of a file: where it is and how it is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeColumn {
    pub index: usize,
    pub format: TimeFormat,
    /// How a `time_utc` column is written (an import profile may say).
    pub style: TimeStyle,
}

/// Every column name the loader knows (lower case); the docs list exactly these.
pub const ACCEPTED_COLUMNS: [&str; 36] = [
    "time_s",
    "time_utc",
    "time_unix_s",
    "range_m",
    "range_km",
    "range_nmi",
    "range_ft",
    "azimuth_deg",
    "azimuth_rad",
    "azimuth_mil",
    "elevation_deg",
    "elevation_rad",
    "elevation_mil",
    "sensor",
    "target",
    "range_rate_mps",
    "x_m",
    "y_m",
    "z_m",
    "heading_deg",
    "heading_rad",
    "heading_mil",
    "pitch_deg",
    "pitch_rad",
    "pitch_mil",
    "roll_deg",
    "roll_rad",
    "roll_mil",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "alt_ft",
    "ship_lat_deg",
    "ship_lon_deg",
    "ship_alt_m",
    "ship_alt_ft",
];

/// Heights above the WGS-84 ellipsoid (method §11.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeightUnit {
    Metres,
    Feet,
}

impl HeightUnit {
    #[must_use]
    pub fn metres(self) -> f64 {
        match self {
            HeightUnit::Metres => 1.0,
            HeightUnit::Feet => 0.3048,
        }
    }
}

/// The quantities a header column can give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Time(TimeFormat),
    Range(RangeUnit),
    Azimuth(AngleUnit),
    Elevation(AngleUnit),
    Sensor,
    Target,
    RangeRate,
    X,
    Y,
    Z,
    Heading(AngleUnit),
    Pitch(AngleUnit),
    Roll(AngleUnit),
    Latitude,
    Longitude,
    Height(HeightUnit),
    ShipLatitude,
    ShipLongitude,
    ShipHeight(HeightUnit),
}

impl Quantity {
    fn from_name(name: &str) -> Option<Self> {
        if let Some((quantity, suffix)) = name.rsplit_once('_') {
            let unit = match suffix {
                "deg" => Some(AngleUnit::Degrees),
                "rad" => Some(AngleUnit::Radians),
                "mil" => Some(AngleUnit::Mils),
                _ => None,
            };
            let angle = unit.and_then(|unit| match quantity {
                "azimuth" => Some(Self::Azimuth(unit)),
                "elevation" => Some(Self::Elevation(unit)),
                "heading" => Some(Self::Heading(unit)),
                "pitch" => Some(Self::Pitch(unit)),
                "roll" => Some(Self::Roll(unit)),
                _ => None,
            });
            if angle.is_some() {
                return angle;
            }
        }
        Some(match name {
            "time_s" => Self::Time(TimeFormat::Relative),
            "time_utc" => Self::Time(TimeFormat::Utc),
            "time_unix_s" => Self::Time(TimeFormat::Unix),
            "range_m" => Self::Range(RangeUnit::Metres),
            "range_km" => Self::Range(RangeUnit::Kilometres),
            "range_nmi" => Self::Range(RangeUnit::NauticalMiles),
            "range_ft" => Self::Range(RangeUnit::Feet),
            "sensor" => Self::Sensor,
            "target" => Self::Target,
            "range_rate_mps" => Self::RangeRate,
            "x_m" => Self::X,
            "y_m" => Self::Y,
            "z_m" => Self::Z,
            "lat_deg" => Self::Latitude,
            "lon_deg" => Self::Longitude,
            "alt_m" => Self::Height(HeightUnit::Metres),
            "alt_ft" => Self::Height(HeightUnit::Feet),
            "ship_lat_deg" => Self::ShipLatitude,
            "ship_lon_deg" => Self::ShipLongitude,
            "ship_alt_m" => Self::ShipHeight(HeightUnit::Metres),
            "ship_alt_ft" => Self::ShipHeight(HeightUnit::Feet),
            _ => return None,
        })
    }

    /// Quantities that differ only by unit (or time format) count as the same quantity.
    fn same_as(self, other: Self) -> bool {
        std::mem::discriminant(&self) == std::mem::discriminant(&other)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TracksColumns {
    pub time: TimeColumn,
    /// method §12: any of the three may be absent, but not all.
    pub range: Option<(usize, RangeUnit)>,
    pub azimuth: Option<(usize, AngleUnit)>,
    pub elevation: Option<(usize, AngleUnit)>,
    pub sensor: Option<usize>,
    pub target: Option<usize>,
    pub range_rate: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SensorsColumns {
    pub sensor: usize,
    pub x: usize,
    pub y: usize,
    pub z: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttitudeColumns {
    pub time: TimeColumn,
    pub heading: (usize, AngleUnit),
    pub pitch: (usize, AngleUnit),
    pub roll: (usize, AngleUnit),
}

/// A geodetic position file (method §11.2): truth rows, or the ship's antenna.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GeodeticColumns {
    pub time: TimeColumn,
    pub latitude: usize,
    pub longitude: usize,
    pub height: (usize, HeightUnit),
    /// Truth files only.
    pub sensor: Option<usize>,
    pub target: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    Tracks(TracksColumns),
    Sensors(SensorsColumns),
    Attitude(AttitudeColumns),
    Truth(GeodeticColumns),
    Ownship(GeodeticColumns),
}

impl FileKind {
    /// The kind's name, as messages use it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FileKind::Tracks(_) => "tracks",
            FileKind::Sensors(_) => "sensors",
            FileKind::Attitude(_) => "attitude",
            FileKind::Truth(_) => "truth",
            FileKind::Ownship(_) => "ownship",
        }
    }

    /// The time column, for the kinds that have one.
    #[must_use]
    pub fn time(self) -> Option<TimeColumn> {
        match self {
            FileKind::Tracks(c) => Some(c.time),
            FileKind::Attitude(c) => Some(c.time),
            FileKind::Truth(c) | FileKind::Ownship(c) => Some(c.time),
            FileKind::Sensors(_) => None,
        }
    }

    /// The same kind with its clock times read in `style`.
    #[must_use]
    pub fn with_time_style(mut self, style: TimeStyle) -> Self {
        match &mut self {
            FileKind::Tracks(c) => c.time.style = style,
            FileKind::Attitude(c) => c.time.style = style,
            FileKind::Truth(c) | FileKind::Ownship(c) => c.time.style = style,
            FileKind::Sensors(_) => {}
        }
        self
    }
}

struct Found {
    quantities: Vec<(usize, Quantity)>,
}

impl Found {
    /// The first column whose quantity `pick` accepts, with what `pick` took from it.
    fn pick<T>(&self, pick: impl Fn(Quantity) -> Option<T>) -> Option<(usize, T)> {
        self.quantities.iter().find_map(|&(i, q)| pick(q).map(|t| (i, t)))
    }

    fn column(&self, want: Quantity) -> Option<usize> {
        self.pick(|q| (q == want).then_some(())).map(|(i, ())| i)
    }
}

/// Detects the file kind from normalised (trimmed, lower-case) header names.
pub(crate) fn detect_kind(file: &str, line: u64, header: &[String]) -> Result<FileKind, LoadError> {
    let found = Found {
        quantities: header
            .iter()
            .enumerate()
            .filter_map(|(i, name)| Quantity::from_name(name).map(|q| (i, q)))
            .collect(),
    };
    let time = found
        .pick(|q| match q {
            Quantity::Time(format) => Some(format),
            _ => None,
        })
        .map(|(index, format)| TimeColumn {
            index,
            format,
            style: TimeStyle::default(),
        });
    let range = found.pick(|q| match q {
        Quantity::Range(u) => Some(u),
        _ => None,
    });
    let azimuth = found.pick(|q| match q {
        Quantity::Azimuth(u) => Some(u),
        _ => None,
    });
    let elevation = found.pick(|q| match q {
        Quantity::Elevation(u) => Some(u),
        _ => None,
    });
    let height = found.pick(|q| match q {
        Quantity::Height(u) => Some(u),
        _ => None,
    });
    let ship_height = found.pick(|q| match q {
        Quantity::ShipHeight(u) => Some(u),
        _ => None,
    });
    let heading = found.pick(|q| match q {
        Quantity::Heading(u) => Some(u),
        _ => None,
    });
    let pitch = found.pick(|q| match q {
        Quantity::Pitch(u) => Some(u),
        _ => None,
    });
    let roll = found.pick(|q| match q {
        Quantity::Roll(u) => Some(u),
        _ => None,
    });
    let [
        latitude,
        longitude,
        ship_latitude,
        ship_longitude,
        sensor,
        target,
        x,
        y,
        z,
    ] = [
        Quantity::Latitude,
        Quantity::Longitude,
        Quantity::ShipLatitude,
        Quantity::ShipLongitude,
        Quantity::Sensor,
        Quantity::Target,
        Quantity::X,
        Quantity::Y,
        Quantity::Z,
    ]
    .map(|q| found.column(q));

    let measures = range.is_some() || azimuth.is_some() || elevation.is_some();
    let kind = if let (Some(time), true) = (time, measures) {
        FileKind::Tracks(TracksColumns {
            time,
            range,
            azimuth,
            elevation,
            sensor,
            target,
            range_rate: found.column(Quantity::RangeRate),
        })
    } else if let (Some(time), Some(latitude), Some(longitude), Some(height)) =
        (time, latitude, longitude, height)
    {
        FileKind::Truth(GeodeticColumns {
            time,
            latitude,
            longitude,
            height,
            sensor,
            target,
        })
    } else if let (Some(time), Some(latitude), Some(longitude), Some(height)) =
        (time, ship_latitude, ship_longitude, ship_height)
    {
        FileKind::Ownship(GeodeticColumns {
            time,
            latitude,
            longitude,
            height,
            sensor: None,
            target: None,
        })
    } else if let (Some(time), Some(heading), Some(pitch), Some(roll)) = (time, heading, pitch, roll) {
        FileKind::Attitude(AttitudeColumns {
            time,
            heading,
            pitch,
            roll,
        })
    } else if let (Some(sensor), Some(x), Some(y), Some(z)) = (sensor, x, y, z) {
        FileKind::Sensors(SensorsColumns { sensor, x, y, z })
    } else {
        let time_name = "time_s|time_utc|time_unix_s";
        // A tracks file needs its time and at least one measurement; each measurement
        // column present counts, as other kinds' columns do.
        let measurement_columns = [range.is_some(), azimuth.is_some(), elevation.is_some()]
            .into_iter()
            .filter(|&m| m)
            .count();
        let candidates: [(&str, Vec<(&str, bool)>); 5] = [
            (
                "tracks",
                vec![
                    (time_name, time.is_some()),
                    (
                        "one of range_m|range_km|range_nmi|range_ft, azimuth_deg|azimuth_rad|azimuth_mil, elevation_deg|elevation_rad|elevation_mil",
                        measures,
                    ),
                ],
            ),
            (
                "truth",
                vec![
                    (time_name, time.is_some()),
                    ("lat_deg", latitude.is_some()),
                    ("lon_deg", longitude.is_some()),
                    ("alt_m|alt_ft", height.is_some()),
                ],
            ),
            (
                "ownship",
                vec![
                    (time_name, time.is_some()),
                    ("ship_lat_deg", ship_latitude.is_some()),
                    ("ship_lon_deg", ship_longitude.is_some()),
                    ("ship_alt_m|ship_alt_ft", ship_height.is_some()),
                ],
            ),
            (
                "attitude",
                vec![
                    (time_name, time.is_some()),
                    ("heading_deg|heading_rad|heading_mil", heading.is_some()),
                    ("pitch_deg|pitch_rad|pitch_mil", pitch.is_some()),
                    ("roll_deg|roll_rad|roll_mil", roll.is_some()),
                ],
            ),
            (
                "sensors",
                vec![
                    ("sensor", sensor.is_some()),
                    ("x_m", x.is_some()),
                    ("y_m", y.is_some()),
                    ("z_m", z.is_some()),
                ],
            ),
        ];
        if let Some(separator) = [';', '\t']
            .into_iter()
            .find(|c| header.iter().any(|h| h.contains(*c)))
        {
            let shown = if separator == ';' { "`;`" } else { "a tab" };
            return Err(LoadError::at(
                file,
                line,
                1,
                format!(
                    "header fits no file kind: the file seems to be separated by {shown}, but its header line has `,` too, so it was read as comma-separated; use one delimiter throughout"
                ),
            ));
        }
        let present = |name: &str, set: &[(&str, bool)]| {
            let found = set.iter().filter(|(_, ok)| *ok).count();
            if name == "tracks" && measures {
                found - 1 + measurement_columns
            } else {
                found
            }
        };
        let mut best = &candidates[0];
        for candidate in &candidates {
            if present(candidate.0, &candidate.1) > present(best.0, &best.1) {
                best = candidate;
            }
        }
        let missing: Vec<&str> = best
            .1
            .iter()
            .filter(|(_, ok)| !ok)
            .map(|(name, _)| *name)
            .collect();
        return Err(LoadError::UnknownHeader {
            at: boresight_core::error::Location {
                file: file.to_owned(),
                line,
                column: 1,
            },
            message: format!(
                "header fits no file kind (tracks, truth, ownship, attitude, sensors); closest is {}, missing: {}. Map its columns with a profile (`boresight profile FILE`, then `--profile`)",
                best.0,
                missing.join(", ")
            ),
        });
    };
    check_no_quantity_twice(file, line, header, &found, kind)?;
    Ok(kind)
}

/// A quantity of the detected kind given by two columns is ambiguous.
fn check_no_quantity_twice(
    file: &str,
    line: u64,
    header: &[String],
    found: &Found,
    kind: FileKind,
) -> Result<(), LoadError> {
    let used = |q: Quantity| match kind {
        FileKind::Tracks(_) => matches!(
            q,
            Quantity::Time(_)
                | Quantity::Range(_)
                | Quantity::Azimuth(_)
                | Quantity::Elevation(_)
                | Quantity::Sensor
                | Quantity::Target
                | Quantity::RangeRate
        ),
        FileKind::Sensors(_) => {
            matches!(q, Quantity::Sensor | Quantity::X | Quantity::Y | Quantity::Z)
        }
        FileKind::Attitude(_) => matches!(
            q,
            Quantity::Time(_) | Quantity::Heading(_) | Quantity::Pitch(_) | Quantity::Roll(_)
        ),
        FileKind::Truth(_) => matches!(
            q,
            Quantity::Time(_)
                | Quantity::Latitude
                | Quantity::Longitude
                | Quantity::Height(_)
                | Quantity::Sensor
                | Quantity::Target
        ),
        FileKind::Ownship(_) => matches!(
            q,
            Quantity::Time(_) | Quantity::ShipLatitude | Quantity::ShipLongitude | Quantity::ShipHeight(_)
        ),
    };
    for (n, &(first, q)) in found.quantities.iter().enumerate() {
        if !used(q) {
            continue;
        }
        if let Some(&(second, _)) = found.quantities[n + 1..].iter().find(|(_, o)| o.same_as(q)) {
            return Err(LoadError::at(
                file,
                line,
                second + 1,
                format!(
                    "header gives one quantity twice: `{}` (column {}) and `{}` (column {})",
                    header[first],
                    first + 1,
                    header[second],
                    second + 1
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_accepted_column_names_a_quantity_and_no_other_does() {
        for name in ACCEPTED_COLUMNS {
            assert!(Quantity::from_name(name).is_some(), "{name}");
        }
        for name in [
            "time",
            "range",
            "azimuth_grad",
            "trk",
            "track_id",
            "lat",
            "ship_lat",
        ] {
            assert!(Quantity::from_name(name).is_none(), "{name}");
        }
    }
}
