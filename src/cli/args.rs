//! Command-line arguments shared by the commands that analyse: the fit's order and
//! window, the other analysis settings, manual spans and scenario names.

use clap::Args;

use boresight_core::settings::{DEFAULT_ORDER, DEFAULT_WINDOW};
use boresight_core::{ManualSpan, Settings, WindowMode};
use boresight_io::manual_span::SpanError;
use boresight_sim::simulate::Scenario;

/// The reference fit's order and window length, shared by every command that analyses.
#[derive(Debug, Clone, Args)]
pub struct FitArgs {
    /// Polynomial order L of the reference fit.
    #[arg(long, default_value_t = DEFAULT_ORDER)]
    pub order: usize,
    /// Tiled window length W (reference points).
    #[arg(long, default_value_t = DEFAULT_WINDOW)]
    pub window: usize,
}

/// Every analysis setting, shared by `analyze` and `bench`.
#[derive(Debug, Clone, Args)]
pub struct AnalysisArgs {
    /// Reference sensor (default: the one with the most measurements).
    #[arg(long)]
    pub reference: Option<String>,
    #[command(flatten)]
    pub fit: FitArgs,
    /// Manual window TARGET:T0:T1 (seconds); repeat for several. Replaces tiling.
    #[arg(long = "span", value_parser = parse_span)]
    pub spans: Vec<ManualSpan>,
    /// Exclude outliers (beyond 5 x 1.4826 x MAD of their sensor's residuals) before every statistic.
    #[arg(long)]
    pub robust: bool,
}

impl AnalysisArgs {
    #[must_use]
    pub fn settings(&self) -> Settings {
        Settings {
            reference: self.reference.clone(),
            order: self.fit.order,
            window_len: self.fit.window,
            windows: if self.spans.is_empty() {
                WindowMode::Tiled
            } else {
                WindowMode::Manual(self.spans.clone())
            },
            robust: self.robust,
        }
    }
}

/// Every scenario `simulate` knows, from the simulator's own list, so `--help` cannot
/// go stale.
pub fn simulate_scenario_names() -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(Scenario::ALL.iter().map(|s| s.name()).chain(["large"]))
}

/// The scenarios of the validation study, listed in `--help` from the simulator's list.
pub fn validate_scenarios() -> impl clap::builder::TypedValueParser<Value = Scenario> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(Scenario::ALL.iter().map(|s| s.name()))
        .try_map(|name| parse_scenario(&name))
}

pub fn parse_scenario(text: &str) -> Result<Scenario, String> {
    Scenario::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
        format!("unknown scenario `{text}` (known: {})", names.join(", "))
    })
}

/// `TARGET:T0:T1` (the target may itself contain `:`), read by the workbench's parser
/// and its errors worded for the command line.
pub fn parse_span(text: &str) -> Result<ManualSpan, String> {
    boresight_io::manual_span::parse_span(text).map_err(|e| match e {
        SpanError::NotThreeParts => format!("`{text}` is not TARGET:T0:T1"),
        SpanError::NoTarget => format!("`{text}` has no target"),
        SpanError::NotANumber { text: s, .. } => format!("`{s}` in `{text}` is not a number"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_parse_with_colons_in_the_target() {
        let span = parse_span("air:1:10.5:20").unwrap();
        assert_eq!((span.target.as_str(), span.t0, span.t1), ("air:1", 10.5, 20.0));
        assert!(parse_span("10:20").is_err());
        assert!(parse_span("a:x:20").is_err());
        assert!(parse_span(":1:2").is_err());
    }
}
