//! What the user chooses for an analysis (method §3–§4 defaults, §10.9 robust switch):
//! reference, order, window length, tiled or manual windows. Shared by the CLI,
//! `validate` and the workbench, so their defaults and limits cannot drift apart.

use crate::error::AnalysisError;

/// method §4: the reference fit's polynomial order when none is chosen.
pub const DEFAULT_ORDER: usize = 7;
/// method §3: reference points per tiled window when none is chosen.
pub const DEFAULT_WINDOW: usize = 40;
/// The highest order the analysis accepts: above it the normal equations of a short
/// window are too ill-conditioned to trust.
pub(crate) const MAX_ORDER: usize = 20;
/// The orders offered interactively and swept when recommending one (method §9).
pub const SWEEP_ORDERS: std::ops::RangeInclusive<usize> = 1..=12;

/// A user-given span on one target (method §3 manual windows).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ManualSpan {
    pub target: String,
    pub t0: f64,
    pub t1: f64,
}

/// How reference windows are chosen (method §3).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum WindowMode {
    /// Tile every reference series, cut at gaps.
    #[default]
    Tiled,
    /// Only the user's spans.
    Manual(Vec<ManualSpan>),
}

/// What the user chose.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// `None`: the sensor with the most measurements.
    pub reference: Option<String>,
    pub order: usize,
    pub window_len: usize,
    pub windows: WindowMode,
    /// method §10.9 robust statistics (outlier exclusion), off by default.
    pub robust: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            reference: None,
            order: DEFAULT_ORDER,
            window_len: DEFAULT_WINDOW,
            windows: WindowMode::Tiled,
            robust: false,
        }
    }
}

impl Settings {
    /// Rejects settings no analysis can run with.
    ///
    /// # Errors
    /// A window length of 0, or an order above `MAX_ORDER`.
    pub fn check(&self) -> Result<(), AnalysisError> {
        if self.window_len == 0 {
            return Err(AnalysisError::InvalidSetting(
                "window length must be at least 1".into(),
            ));
        }
        if self.order > MAX_ORDER {
            return Err(AnalysisError::InvalidSetting(format!(
                "polynomial order {} is too high (at most {MAX_ORDER})",
                self.order
            )));
        }
        Ok(())
    }
}

/// The analysis as a user picks it interactively: [`Settings`] with the manual spans
/// kept while tiled windows are chosen, so switching back to manual finds them again.
/// The workbench keeps one, its undo history steps through them, and a session file
/// holds the [`Settings`] it gives: a new analysis setting is added here and in
/// [`Settings`], nowhere else.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct AnalysisChoice {
    pub reference: Option<String>,
    pub order: usize,
    pub window_len: usize,
    pub manual_windows: bool,
    pub manual_spans: Vec<ManualSpan>,
    /// method §10.9 robust statistics.
    pub robust: bool,
}

impl Default for AnalysisChoice {
    fn default() -> Self {
        let mut choice = AnalysisChoice {
            reference: None,
            order: 0,
            window_len: 0,
            manual_windows: false,
            manual_spans: Vec::new(),
            robust: false,
        };
        choice.take(&Settings::default());
        choice
    }
}

impl AnalysisChoice {
    /// The settings an analysis runs with.
    #[must_use]
    pub fn settings(&self) -> Settings {
        Settings {
            reference: self.reference.clone(),
            order: self.order,
            window_len: self.window_len,
            windows: if self.manual_windows {
                WindowMode::Manual(self.manual_spans.clone())
            } else {
                WindowMode::Tiled
            },
            robust: self.robust,
        }
    }

    /// Takes on `settings` (a session's, say); tiled windows keep the spans there were.
    pub fn take(&mut self, settings: &Settings) {
        self.reference.clone_from(&settings.reference);
        self.order = settings.order;
        self.window_len = settings.window_len;
        match &settings.windows {
            WindowMode::Tiled => self.manual_windows = false,
            WindowMode::Manual(spans) => {
                self.manual_windows = true;
                self.manual_spans.clone_from(spans);
            }
        }
        self.robust = settings.robust;
    }
}

/// Which method's verdicts lead: the paper's (method §6) or the calibrated ones (§9).
/// Both are always computed and shown; this picks the one shown first, on screen, in
/// the report and in a session file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    // The workbench's settings once wrote the names capitalised.
    #[default]
    #[serde(alias = "Paper")]
    Paper,
    #[serde(alias = "Calibrated")]
    Calibrated,
}

impl Method {
    /// As a button says it.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Method::Paper => "Paper",
            Method::Calibrated => "Calibrated",
        }
    }

    /// As files and the command line write it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Calibrated => "calibrated",
        }
    }

    /// The method named `name` (`paper` or `calibrated`).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        [Method::Paper, Method::Calibrated]
            .into_iter()
            .find(|m| m.name() == name)
    }

    #[must_use]
    pub fn other(self) -> Self {
        match self {
            Method::Paper => Method::Calibrated,
            Method::Calibrated => Method::Paper,
        }
    }
}
