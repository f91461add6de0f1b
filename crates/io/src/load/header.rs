//! File-kind detection from the header row (method §1, §10.1, §11.1 time formats, §11.2
//! geodetic kinds, §11.4 units and delimiters).

use super::columns::{AngleUnit, HeightUnit, Quantity, RangeUnit, TimeFormat, names_of};
use crate::time_style::TimeStyle;
use boresight_core::error::LoadError;

/// The time column of a file: where it is and how it is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeColumn {
    pub index: usize,
    pub format: TimeFormat,
    /// How a `time_utc` column is written (an import profile may say).
    pub style: TimeStyle,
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

/// The header's columns that name a quantity, in header order.
struct Found {
    quantities: Vec<(usize, Quantity)>,
}

impl Found {
    fn of(header: &[String]) -> Self {
        Found {
            quantities: header
                .iter()
                .enumerate()
                .filter_map(|(i, name)| Quantity::from_name(name).map(|q| (i, q)))
                .collect(),
        }
    }

    /// The first column whose quantity `pick` accepts, with what `pick` took from it.
    fn pick<T>(&self, pick: impl Fn(Quantity) -> Option<T>) -> Option<(usize, T)> {
        self.quantities.iter().find_map(|&(i, q)| pick(q).map(|t| (i, t)))
    }

    fn column(&self, want: Quantity) -> Option<usize> {
        self.pick(|q| (q == want).then_some(())).map(|(i, ())| i)
    }
}

/// The first column of each quantity a header gives, which the kinds are built from.
struct Picks {
    time: Option<TimeColumn>,
    range: Option<(usize, RangeUnit)>,
    azimuth: Option<(usize, AngleUnit)>,
    elevation: Option<(usize, AngleUnit)>,
    height: Option<(usize, HeightUnit)>,
    ship_height: Option<(usize, HeightUnit)>,
    heading: Option<(usize, AngleUnit)>,
    pitch: Option<(usize, AngleUnit)>,
    roll: Option<(usize, AngleUnit)>,
    latitude: Option<usize>,
    longitude: Option<usize>,
    ship_latitude: Option<usize>,
    ship_longitude: Option<usize>,
    sensor: Option<usize>,
    target: Option<usize>,
    x: Option<usize>,
    y: Option<usize>,
    z: Option<usize>,
    range_rate: Option<usize>,
}

impl Picks {
    fn of(found: &Found) -> Self {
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
            range_rate,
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
            Quantity::RangeRate,
        ]
        .map(|q| found.column(q));
        Picks {
            time: found
                .pick(|q| match q {
                    Quantity::Time(format) => Some(format),
                    _ => None,
                })
                .map(|(index, format)| TimeColumn {
                    index,
                    format,
                    style: TimeStyle::default(),
                }),
            range: found.pick(|q| match q {
                Quantity::Range(u) => Some(u),
                _ => None,
            }),
            azimuth: found.pick(|q| match q {
                Quantity::Azimuth(u) => Some(u),
                _ => None,
            }),
            elevation: found.pick(|q| match q {
                Quantity::Elevation(u) => Some(u),
                _ => None,
            }),
            height: found.pick(|q| match q {
                Quantity::Height(u) => Some(u),
                _ => None,
            }),
            ship_height: found.pick(|q| match q {
                Quantity::ShipHeight(u) => Some(u),
                _ => None,
            }),
            heading: found.pick(|q| match q {
                Quantity::Heading(u) => Some(u),
                _ => None,
            }),
            pitch: found.pick(|q| match q {
                Quantity::Pitch(u) => Some(u),
                _ => None,
            }),
            roll: found.pick(|q| match q {
                Quantity::Roll(u) => Some(u),
                _ => None,
            }),
            latitude,
            longitude,
            ship_latitude,
            ship_longitude,
            sensor,
            target,
            x,
            y,
            z,
            range_rate,
        }
    }

    /// Whether the header gives at least one measurement (method §12).
    fn measures(&self) -> bool {
        self.range.is_some() || self.azimuth.is_some() || self.elevation.is_some()
    }

    /// The kind the picked columns make, tried in this order: tracks, truth, ownship,
    /// attitude, sensors.
    fn kind(&self) -> Option<FileKind> {
        let p = self;
        Some(if let (Some(time), true) = (p.time, p.measures()) {
            FileKind::Tracks(TracksColumns {
                time,
                range: p.range,
                azimuth: p.azimuth,
                elevation: p.elevation,
                sensor: p.sensor,
                target: p.target,
                range_rate: p.range_rate,
            })
        } else if let (Some(time), Some(latitude), Some(longitude), Some(height)) =
            (p.time, p.latitude, p.longitude, p.height)
        {
            FileKind::Truth(GeodeticColumns {
                time,
                latitude,
                longitude,
                height,
                sensor: p.sensor,
                target: p.target,
            })
        } else if let (Some(time), Some(latitude), Some(longitude), Some(height)) =
            (p.time, p.ship_latitude, p.ship_longitude, p.ship_height)
        {
            FileKind::Ownship(GeodeticColumns {
                time,
                latitude,
                longitude,
                height,
                sensor: None,
                target: None,
            })
        } else if let (Some(time), Some(heading), Some(pitch), Some(roll)) =
            (p.time, p.heading, p.pitch, p.roll)
        {
            FileKind::Attitude(AttitudeColumns {
                time,
                heading,
                pitch,
                roll,
            })
        } else if let (Some(sensor), Some(x), Some(y), Some(z)) = (p.sensor, p.x, p.y, p.z) {
            FileKind::Sensors(SensorsColumns { sensor, x, y, z })
        } else {
            return None;
        })
    }

    /// Each kind with what it needs (the names that give each quantity, from the one
    /// table of columns) and whether the header gives it.
    fn needs(&self) -> [(&'static str, Vec<(String, bool)>); 5] {
        let time = (
            names_of(Quantity::Time(TimeFormat::Relative)),
            self.time.is_some(),
        );
        let need = |quantity: Quantity, given: bool| (names_of(quantity), given);
        let measurements = [
            Quantity::Range(RangeUnit::Metres),
            Quantity::Azimuth(AngleUnit::Degrees),
            Quantity::Elevation(AngleUnit::Degrees),
        ]
        .map(names_of)
        .join(", ");
        [
            (
                "tracks",
                vec![time.clone(), (format!("one of {measurements}"), self.measures())],
            ),
            (
                "truth",
                vec![
                    time.clone(),
                    need(Quantity::Latitude, self.latitude.is_some()),
                    need(Quantity::Longitude, self.longitude.is_some()),
                    need(Quantity::Height(HeightUnit::Metres), self.height.is_some()),
                ],
            ),
            (
                "ownship",
                vec![
                    time.clone(),
                    need(Quantity::ShipLatitude, self.ship_latitude.is_some()),
                    need(Quantity::ShipLongitude, self.ship_longitude.is_some()),
                    need(
                        Quantity::ShipHeight(HeightUnit::Metres),
                        self.ship_height.is_some(),
                    ),
                ],
            ),
            (
                "attitude",
                vec![
                    time,
                    need(Quantity::Heading(AngleUnit::Degrees), self.heading.is_some()),
                    need(Quantity::Pitch(AngleUnit::Degrees), self.pitch.is_some()),
                    need(Quantity::Roll(AngleUnit::Degrees), self.roll.is_some()),
                ],
            ),
            (
                "sensors",
                vec![
                    need(Quantity::Sensor, self.sensor.is_some()),
                    need(Quantity::X, self.x.is_some()),
                    need(Quantity::Y, self.y.is_some()),
                    need(Quantity::Z, self.z.is_some()),
                ],
            ),
        ]
    }
}

/// Detects the file kind from normalised (trimmed, lower-case) header names.
pub(crate) fn detect_kind(file: &str, line: u64, header: &[String]) -> Result<FileKind, LoadError> {
    let found = Found::of(header);
    let picks = Picks::of(&found);
    let kind = picks.kind().ok_or_else(|| no_kind(file, line, header, &picks))?;
    check_no_quantity_twice(file, line, header, &found, kind)?;
    Ok(kind)
}

/// Why a header fits no kind: a second delimiter in it, else the closest kind and what
/// it misses.
fn no_kind(file: &str, line: u64, header: &[String], picks: &Picks) -> LoadError {
    if let Some(separator) = [';', '\t']
        .into_iter()
        .find(|c| header.iter().any(|h| h.contains(*c)))
    {
        let shown = if separator == ';' { "`;`" } else { "a tab" };
        return LoadError::at(
            file,
            line,
            1,
            format!(
                "header fits no file kind: the file seems to be separated by {shown}, but its header line has `,` too, so it was read as comma-separated; use one delimiter throughout"
            ),
        );
    }
    // A tracks file needs its time and at least one measurement; each measurement
    // column present counts, as other kinds' columns do.
    let measurement_columns = [
        picks.range.is_some(),
        picks.azimuth.is_some(),
        picks.elevation.is_some(),
    ]
    .into_iter()
    .filter(|&m| m)
    .count();
    let present = |name: &str, set: &[(String, bool)]| {
        let found = set.iter().filter(|(_, ok)| *ok).count();
        if name == "tracks" && picks.measures() {
            found - 1 + measurement_columns
        } else {
            found
        }
    };
    let candidates = picks.needs();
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
        .map(|(name, _)| name.as_str())
        .collect();
    LoadError::UnknownHeader {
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
    }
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
