//! What the workbench remembers between runs. Results are recomputed, never stored.

use serde::{Deserialize, Serialize};

use boresight_core::{AnalysisChoice, Parameter, Settings};

/// How angles are shown on screen (exports stay in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum AngleUnit {
    #[default]
    Degrees,
    Milliradians,
}

impl AngleUnit {
    /// Converts a value in degrees to this unit.
    #[must_use]
    pub fn from_degrees(self, degrees: f64) -> f64 {
        match self {
            AngleUnit::Degrees => degrees,
            AngleUnit::Milliradians => degrees.to_radians() * 1000.0,
        }
    }

    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            AngleUnit::Degrees => "deg",
            AngleUnit::Milliradians => "mrad",
        }
    }

    /// A statistic of `p` as shown: metres stay, angles (deg) go to this unit.
    #[must_use]
    pub fn show(self, p: Parameter, value: f64) -> f64 {
        match p {
            Parameter::Range => value,
            Parameter::Azimuth | Parameter::Elevation => self.from_degrees(value),
        }
    }

    /// The shown unit of `p`'s statistics.
    #[must_use]
    pub fn unit_of(self, p: Parameter) -> &'static str {
        match p {
            Parameter::Range => "m",
            Parameter::Azimuth | Parameter::Elevation => self.label(),
        }
    }
}

pub use boresight_core::settings::Method;

/// The central views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum View {
    Tracks,
    Residuals,
    Histograms,
    KsTest,
    #[default]
    Results,
    OrderSweep,
    ErrorModel,
    Plan,
}

impl View {
    pub const ALL: [View; 8] = [
        View::Results,
        View::Tracks,
        View::Residuals,
        View::Histograms,
        View::KsTest,
        View::OrderSweep,
        View::ErrorModel,
        View::Plan,
    ];

    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            View::Tracks => "Tracks",
            View::Residuals => "Residuals",
            View::Histograms => "Histograms",
            View::KsTest => "K-S",
            View::Results => "Results",
            View::OrderSweep => "Order sweep",
            View::ErrorModel => "Error model",
            View::Plan => "Plan view",
        }
    }
}

/// The side panel's load options as typed: the date of times of day and the rename
/// file's path (checked when a load starts).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct LoadFields {
    pub date: String,
    pub rename: String,
}

/// Persisted UI state (eframe storage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct UiSettings {
    /// What the analysis runs with (reference, order, window length, windows, robust).
    pub choice: AnalysisChoice,
    /// Only this target in the plots (`None`: all).
    pub target_filter: Option<String>,
    pub angle_unit: AngleUnit,
    pub view: View,
    /// 0 range, 1 azimuth, 2 elevation.
    pub track_parameter: usize,
    /// The sensor the residual, histogram and K-S views show.
    pub focus_sensor: Option<String>,
    /// Window highlighted in the track view (number).
    pub selected_window: Option<usize>,
    /// Dragging on the track plot adds a manual window instead of panning.
    pub drag_adds_window: bool,
    pub method: Method,
    pub plan_view: PlanView,
    /// Import profiles made in the import dialog, tried on every file opened.
    pub import_profiles: Vec<boresight_io::load::profile::ImportProfile>,
    /// The date of times of day and the rename file, as typed.
    pub load: LoadFields,
    /// Session files saved or opened, newest first.
    pub recent_sessions: Vec<String>,
}

/// What the plan view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PlanView {
    /// The corrected tracks around the ship.
    #[default]
    AroundShip,
    /// On the map: east and north of the first ship position (needs an ownship file).
    Map,
}

impl Default for UiSettings {
    fn default() -> Self {
        UiSettings {
            choice: AnalysisChoice::default(),
            target_filter: None,
            angle_unit: AngleUnit::Degrees,
            view: View::Results,
            track_parameter: 0,
            focus_sensor: None,
            selected_window: None,
            drag_adds_window: false,
            method: Method::default(),
            plan_view: PlanView::AroundShip,
            import_profiles: Vec::new(),
            load: LoadFields::default(),
            recent_sessions: Vec::new(),
        }
    }
}

impl UiSettings {
    /// The analysis settings these UI settings ask for.
    #[must_use]
    pub fn analysis(&self) -> Settings {
        self.choice.settings()
    }
}
