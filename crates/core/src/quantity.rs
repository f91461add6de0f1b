//! The measured quantities (method §5, §7 order; §10.4 range rate): what a residual or
//! a results row is about, with its name and unit.

/// The measured parameters, in method §7's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    Range,
    Azimuth,
    Elevation,
}

impl Parameter {
    pub const ALL: [Parameter; 3] = [Parameter::Range, Parameter::Azimuth, Parameter::Elevation];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Range => "range",
            Parameter::Azimuth => "azimuth",
            Parameter::Elevation => "elevation",
        }
    }

    /// The unit residuals and statistics are given in.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::Range => "m",
            Parameter::Azimuth | Parameter::Elevation => "deg",
        }
    }

    /// Angles are shown in the user's unit; metres as they are.
    #[must_use]
    pub fn is_angle(self) -> bool {
        matches!(self, Parameter::Azimuth | Parameter::Elevation)
    }
}

/// What a results row is about: one of the three positions, or the range rate (§10.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    Position(Parameter),
    RangeRate,
}

impl RowKind {
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            RowKind::Position(p) => p.name(),
            RowKind::RangeRate => "range_rate",
        }
    }

    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            RowKind::Position(p) => p.unit(),
            RowKind::RangeRate => "m/s",
        }
    }

    /// Angles are shown in the user's unit; metres and m/s as they are.
    #[must_use]
    pub fn is_angle(self) -> bool {
        matches!(self, RowKind::Position(p) if p.is_angle())
    }
}
