//! What the user can ask of the workbench, and what a save writes. Views and the side
//! panel push [`Action`]s while they draw; the workbench carries them out after the
//! frame's drawing, so no drawing code opens a dialog or starts a job.

use boresight_io::report::plots::PlotKind;
use boresight_io::tables::kind::TableKind;

/// What the user asked for; carried out by the workbench outside the drawing code.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    OpenDialog,
    OpenTypedPaths,
    /// Pick the rename file with the file dialog.
    PickRenames,
    /// Pick the limits file of acceptance against tolerances.
    PickLimits,
    /// Load the last files again with the date and renames now given.
    Reload,
    LoadDemo,
    ClearTrial,
    /// Write one of the analysis's tables (CSV, or Parquet by the file's extension).
    ExportTable(TableKind),
    /// Write the trial report (HTML).
    ExportReport,
    /// The shown sensor's residual plots (histograms in that view) as an SVG file.
    ExportSvg,
    Screenshot(ShotKind),
    SaveSession,
    /// Pick a session file with the file dialog.
    OpenSessionDialog,
    /// Open this entry of the recent sessions.
    OpenRecentSession(usize),
    /// Go one edit back or forward (windows and analysis settings).
    Undo,
    Redo,
    /// Remove the selected manual window.
    DeleteSelectedWindow,
    /// Copy the results table as tab-separated text.
    CopyResultsTable,
}

/// The tables the side panel offers to export, with their buttons' labels.
pub(crate) const EXPORTED_TABLES: [(&str, TableKind); 3] = [
    ("results", TableKind::Results),
    ("residuals", TableKind::Residuals),
    ("fit", TableKind::Fit),
];

/// What a PNG screenshot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShotKind {
    Window,
    Plot,
}

/// What a save writes, once its path is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SaveTarget {
    Table(TableKind),
    Report,
    Png(ShotKind),
    /// A sensor's plots as SVG.
    Svg(PlotKind),
    /// An import profile the import dialog made.
    Profile,
    /// A session file of the workbench's state.
    Session,
}

impl SaveTarget {
    /// The file name a save suggests, and its extension.
    pub(crate) fn default_name(self) -> (String, &'static str) {
        let (name, extension) = match self {
            SaveTarget::Table(kind) => return (kind.file_name(), "csv"),
            SaveTarget::Report => ("report.html", "html"),
            SaveTarget::Profile => ("profile.json", "json"),
            SaveTarget::Session => ("trial.boresight.json", "json"),
            SaveTarget::Png(ShotKind::Window) => ("boresight.png", "png"),
            SaveTarget::Png(ShotKind::Plot) => ("plot.png", "png"),
            SaveTarget::Svg(PlotKind::Residuals) => ("residuals.svg", "svg"),
            SaveTarget::Svg(PlotKind::Histograms) => ("histograms.svg", "svg"),
        };
        (name.to_owned(), extension)
    }

    /// What is saved, for the prompt's title.
    pub(crate) fn what(self) -> &'static str {
        match self {
            SaveTarget::Table(kind) => kind.description(),
            SaveTarget::Report => "the trial report",
            SaveTarget::Profile => "the import profile",
            SaveTarget::Session => "the session",
            SaveTarget::Png(ShotKind::Window) => "a screenshot of the window",
            SaveTarget::Png(ShotKind::Plot) => "a screenshot of the view",
            SaveTarget::Svg(PlotKind::Residuals) => "the residual plots (SVG)",
            SaveTarget::Svg(PlotKind::Histograms) => "the histograms (SVG)",
        }
    }

    /// Whether the save writes something made from the analysis's results.
    pub(crate) fn needs_results(self) -> bool {
        matches!(
            self,
            SaveTarget::Table(_) | SaveTarget::Report | SaveTarget::Svg(_) | SaveTarget::Session
        )
    }

    /// Whether the save runs as an export job (one at a time).
    pub(crate) fn is_export(self) -> bool {
        matches!(
            self,
            SaveTarget::Table(_) | SaveTarget::Report | SaveTarget::Svg(_)
        )
    }
}
