//! A truth recording on another clock than the ship's (a GNSS pod logging local time as
//! UTC): most of its rows fall outside the ship's own position series and would be
//! dropped, and the analysis would quietly lose its reference. This names both spans in
//! clock time and how far apart they are, so the load stops with the cause in view.

use boresight_core::clock::{duration_text, span_text};

/// A truth sensor whose rows lie mostly (more than half) outside the ownship span.
pub(crate) struct TruthOffClock<'a> {
    pub sensor: &'a str,
    pub outside: usize,
    pub rows: usize,
    /// (first, last) time_s of the truth rows and of the ownship series.
    pub truth_span: (f64, f64),
    pub ownship_span: (f64, f64),
}

/// An offset within this of a whole hour or half hour reads like a time zone.
const ZONE_SLACK_S: f64 = 120.0;

impl TruthOffClock<'_> {
    /// Whether too much of the truth is lost to carry on.
    #[must_use]
    pub fn loses_most(&self) -> bool {
        2 * self.outside > self.rows
    }

    /// The message: both spans (in clock time when the trial has one) and their offset.
    #[must_use]
    pub fn message(&self, epoch_unix_s: Option<i64>) -> String {
        let span = |span| span_text(epoch_unix_s, span);
        let offset_s = self.truth_span.0 - self.ownship_span.0;
        let half_hours = (offset_s.abs() / 1800.0).round();
        let zone = if half_hours >= 1.0 && (offset_s.abs() - half_hours * 1800.0).abs() <= ZONE_SLACK_S {
            " — local time?"
        } else {
            ""
        };
        format!(
            "truth `{}`: {} of {} rows lie outside the ship's own position series (truth {}, ownship {}: {} apart{zone}); the ship's position is not extrapolated, so the truth would be lost. Check the truth recording's time zone or offset (a profile can give it: docs/inputs.md)",
            self.sensor,
            self.outside,
            self.rows,
            span(self.truth_span),
            span(self.ownship_span),
            duration_text(offset_s.abs()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_hours_off_reads_as_local_time_with_both_spans() {
        let off = TruthOffClock {
            sensor: "tspi",
            outside: 348,
            rows: 370,
            truth_span: (7200.0, 7570.0),
            ownship_span: (0.0, 420.0),
        };
        assert!(off.loses_most());
        // 2026-05-01T10:00:00Z.
        let message = off.message(Some(1_777_629_600));
        assert!(
            message.contains(
                "truth 12:00:00Z–12:06:10Z, ownship 10:00:00Z–10:07:00Z: 2 h 00 m apart — local time?"
            ),
            "{message}"
        );
        let near = TruthOffClock {
            truth_span: (95.0, 500.0),
            outside: 100,
            ..off
        };
        assert!(!near.loses_most());
        assert!(
            near.message(None)
                .contains("truth 95.0–500.0 s, ownship 0.0–420.0 s: 1 m 35 s apart)")
        );
    }
}
