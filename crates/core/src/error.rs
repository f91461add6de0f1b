//! Error types of the logic layer. Messages are written for the trial engineer.

use std::fmt;

/// Where in an input file something went wrong (1-based line and column).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: u64,
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// A file could not be loaded. Displays as `FILE:LINE:COLUMN: message`, or
/// `FILE: message` where no line applies (missing file, empty file).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LoadError {
    #[error("{at}: {message}")]
    At { at: Location, message: String },
    /// A header that fits no file kind: the workbench offers its import dialog.
    #[error("{at}: {message}")]
    UnknownHeader { at: Location, message: String },
    #[error("{file}: {message}")]
    File { file: String, message: String },
    /// A binary file (method §13): `FILE:@OFFSET: message`, the offset in bytes.
    #[error("{file}:@{offset}: {message}")]
    AtByte {
        file: String,
        offset: u64,
        message: String,
    },
    /// The user stopped the load (the workbench's Cancel).
    #[error("loading cancelled")]
    Cancelled,
}

impl LoadError {
    pub fn at(file: &str, line: u64, column: usize, message: impl Into<String>) -> Self {
        LoadError::At {
            at: Location {
                file: file.to_owned(),
                line,
                column,
            },
            message: message.into(),
        }
    }

    pub fn file(file: &str, message: impl Into<String>) -> Self {
        LoadError::File {
            file: file.to_owned(),
            message: message.into(),
        }
    }

    /// The line the error points at, if it points at one.
    #[must_use]
    pub fn line(&self) -> Option<u64> {
        match self {
            LoadError::At { at, .. } | LoadError::UnknownHeader { at, .. } => Some(at.line),
            LoadError::File { .. } | LoadError::AtByte { .. } | LoadError::Cancelled => None,
        }
    }

    /// The file of a header that fits no kind, when that is the error.
    #[must_use]
    pub fn unknown_header_file(&self) -> Option<&str> {
        match self {
            LoadError::UnknownHeader { at, .. } => Some(&at.file),
            _ => None,
        }
    }
}

/// The analysis could not run with these settings on this trial.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("the trial has no measurements")]
    EmptyTrial,
    #[error(
        "unknown reference sensor `{name}` (sensors: {known}); a sensor under another name can be renamed on load (--rename)"
    )]
    UnknownReference { name: String, known: String },
    /// method §12: the reference must measure range, azimuth and elevation in every row.
    #[error(
        "reference sensor `{name}` does not measure range, azimuth and elevation in every row (first incomplete row: {first_incomplete}); choose a complete sensor"
    )]
    PartialReference { name: String, first_incomplete: String },
    #[error(
        "no sensor measures range, azimuth and elevation in every row, so none can be the reference (partial sensors: {partial})"
    )]
    NoCompleteSensor { partial: String },
    #[error(
        "reference sensor `{reference}` has no measurements of target `{target}`; a target under another id can be renamed on load (--rename)"
    )]
    UnknownTarget { reference: String, target: String },
    #[error(
        "manual window {target}:{t0}:{t1} holds {points} reference points; order {order} needs at least {needed}"
    )]
    ManualWindowTooSmall {
        target: String,
        t0: f64,
        t1: f64,
        points: usize,
        order: usize,
        needed: usize,
    },
    #[error("invalid manual window {target}:{t0}:{t1}: start must not be after end")]
    ManualWindowReversed { target: String, t0: f64, t1: f64 },
    #[error("no usable window: {why}")]
    NoUsableWindow { why: String },
    #[error(
        "reference fit failed in window {window} (target `{target}`, {parameter}): the normal equations are not positive definite; try a lower order"
    )]
    FitFailed {
        window: usize,
        target: String,
        parameter: &'static str,
    },
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    #[error("no sensor other than the reference could be compared: {why}")]
    NothingCompared { why: String },
}
