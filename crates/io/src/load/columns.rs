//! Every column name the loader reads, written once: the quantity and unit each gives,
//! grouped as a user looks for them (method §1, §10.1, §11.1, §11.2, §11.4 units). Header
//! detection, its messages, import profiles and the workbench's import dialog all read
//! this one table.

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
pub(super) enum Quantity {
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
    /// The quantity a (trimmed, lower-case) header name gives, if it is one the loader reads.
    pub(super) fn from_name(name: &str) -> Option<Self> {
        accepted().find(|c| c.name == name).map(|c| c.quantity)
    }

    /// Quantities that differ only by unit (or time format) count as the same quantity.
    pub(super) fn same_as(self, other: Self) -> bool {
        std::mem::discriminant(&self) == std::mem::discriminant(&other)
    }
}

/// One column name the loader reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AcceptedColumn {
    /// Lower case, as a normalised header gives it.
    pub name: &'static str,
    pub(super) quantity: Quantity,
}

const fn column(name: &'static str, quantity: Quantity) -> AcceptedColumn {
    AcceptedColumn { name, quantity }
}

/// Columns as a user looks for them: time, identity, measurement, position, attitude.
#[derive(Debug, Clone, Copy)]
pub struct ColumnGroup {
    pub name: &'static str,
    pub columns: &'static [AcceptedColumn],
}

/// The one table of the columns the loader reads, by group; within a quantity, its
/// units in the order messages list them.
pub const COLUMN_GROUPS: [ColumnGroup; 5] = [
    ColumnGroup {
        name: "time",
        columns: &[
            column("time_s", Quantity::Time(TimeFormat::Relative)),
            column("time_utc", Quantity::Time(TimeFormat::Utc)),
            column("time_unix_s", Quantity::Time(TimeFormat::Unix)),
        ],
    },
    ColumnGroup {
        name: "identity",
        columns: &[
            column("sensor", Quantity::Sensor),
            column("target", Quantity::Target),
        ],
    },
    ColumnGroup {
        name: "measurement",
        columns: &[
            column("range_m", Quantity::Range(RangeUnit::Metres)),
            column("range_km", Quantity::Range(RangeUnit::Kilometres)),
            column("range_nmi", Quantity::Range(RangeUnit::NauticalMiles)),
            column("range_ft", Quantity::Range(RangeUnit::Feet)),
            column("azimuth_deg", Quantity::Azimuth(AngleUnit::Degrees)),
            column("azimuth_rad", Quantity::Azimuth(AngleUnit::Radians)),
            column("azimuth_mil", Quantity::Azimuth(AngleUnit::Mils)),
            column("elevation_deg", Quantity::Elevation(AngleUnit::Degrees)),
            column("elevation_rad", Quantity::Elevation(AngleUnit::Radians)),
            column("elevation_mil", Quantity::Elevation(AngleUnit::Mils)),
            column("range_rate_mps", Quantity::RangeRate),
        ],
    },
    ColumnGroup {
        name: "position",
        columns: &[
            column("x_m", Quantity::X),
            column("y_m", Quantity::Y),
            column("z_m", Quantity::Z),
            column("lat_deg", Quantity::Latitude),
            column("lon_deg", Quantity::Longitude),
            column("alt_m", Quantity::Height(HeightUnit::Metres)),
            column("alt_ft", Quantity::Height(HeightUnit::Feet)),
            column("ship_lat_deg", Quantity::ShipLatitude),
            column("ship_lon_deg", Quantity::ShipLongitude),
            column("ship_alt_m", Quantity::ShipHeight(HeightUnit::Metres)),
            column("ship_alt_ft", Quantity::ShipHeight(HeightUnit::Feet)),
        ],
    },
    ColumnGroup {
        name: "attitude",
        columns: &[
            column("heading_deg", Quantity::Heading(AngleUnit::Degrees)),
            column("heading_rad", Quantity::Heading(AngleUnit::Radians)),
            column("heading_mil", Quantity::Heading(AngleUnit::Mils)),
            column("pitch_deg", Quantity::Pitch(AngleUnit::Degrees)),
            column("pitch_rad", Quantity::Pitch(AngleUnit::Radians)),
            column("pitch_mil", Quantity::Pitch(AngleUnit::Mils)),
            column("roll_deg", Quantity::Roll(AngleUnit::Degrees)),
            column("roll_rad", Quantity::Roll(AngleUnit::Radians)),
            column("roll_mil", Quantity::Roll(AngleUnit::Mils)),
        ],
    },
];

/// How many columns [`COLUMN_GROUPS`] holds.
const fn column_count() -> usize {
    let mut count = 0;
    let mut g = 0;
    while g < COLUMN_GROUPS.len() {
        count += COLUMN_GROUPS[g].columns.len();
        g += 1;
    }
    count
}

/// Every column name the loader reads (lower case), from [`COLUMN_GROUPS`]; the docs
/// list exactly these.
pub const ACCEPTED_COLUMNS: [&str; column_count()] = {
    let mut names = [""; column_count()];
    let mut n = 0;
    let mut g = 0;
    while g < COLUMN_GROUPS.len() {
        let columns = COLUMN_GROUPS[g].columns;
        let mut c = 0;
        while c < columns.len() {
            names[n] = columns[c].name;
            n += 1;
            c += 1;
        }
        g += 1;
    }
    names
};

/// Every accepted column, in the table's order.
fn accepted() -> impl Iterator<Item = &'static AcceptedColumn> {
    COLUMN_GROUPS.iter().flat_map(|g| g.columns)
}

/// The names that give `quantity` in any unit, as messages list them: `a|b|c`.
pub(super) fn names_of(quantity: Quantity) -> String {
    accepted()
        .filter(|c| c.quantity.same_as(quantity))
        .map(|c| c.name)
        .collect::<Vec<_>>()
        .join("|")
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

    #[test]
    fn no_column_is_written_twice() {
        let mut names = ACCEPTED_COLUMNS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), ACCEPTED_COLUMNS.len());
    }
}
