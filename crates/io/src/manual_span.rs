//! A manual window (method §3) from the text a user gives: the command line's
//! `TARGET:T0:T1` and the workbench's target, start and end fields, read by one parser;
//! the times are plain decimals, as in the input files (method §1).

use crate::load::csv_rows::parse_plain_decimal;
use boresight_core::ManualSpan;

/// Why a span's text gives no span; each caller words it for where it was typed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SpanError {
    /// The text is not `TARGET:T0:T1`.
    NotThreeParts,
    /// The target is empty.
    NoTarget,
    /// The start (`start` true) or the end is not a finite number: the text as given.
    NotANumber { start: bool, text: String },
}

/// `TARGET:T0:T1`; the target may itself contain `:`.
///
/// # Errors
/// The text has fewer than three parts, an empty target, or a time that is not a number.
pub fn parse_span(text: &str) -> Result<ManualSpan, SpanError> {
    let mut parts = text.rsplitn(3, ':');
    let (Some(t1), Some(t0), Some(target)) = (parts.next(), parts.next(), parts.next()) else {
        return Err(SpanError::NotThreeParts);
    };
    span_of(target, t0, t1)
}

/// The span on `target` from `t0` to `t1` (seconds, plain decimals; surrounding blanks
/// are ignored). Whether it is reversed is the analysis's to say (method §3).
///
/// # Errors
/// An empty target, or a time that is not a finite number.
pub fn span_of(target: &str, t0: &str, t1: &str) -> Result<ManualSpan, SpanError> {
    let number = |text: &str, start: bool| {
        parse_plain_decimal(text.trim())
            .filter(|v| v.is_finite())
            .ok_or_else(|| SpanError::NotANumber {
                start,
                text: text.to_owned(),
            })
    };
    if target.is_empty() {
        return Err(SpanError::NoTarget);
    }
    Ok(ManualSpan {
        target: target.to_owned(),
        t0: number(t0, true)?,
        t1: number(t1, false)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_parse_with_colons_in_the_target() {
        let span = parse_span("air:1:10.5:20").unwrap();
        assert_eq!((span.target.as_str(), span.t0, span.t1), ("air:1", 10.5, 20.0));
        assert_eq!(parse_span("10:20"), Err(SpanError::NotThreeParts));
        assert_eq!(
            parse_span("a:x:20"),
            Err(SpanError::NotANumber {
                start: true,
                text: "x".to_owned()
            })
        );
        assert_eq!(parse_span(":1:2"), Err(SpanError::NoTarget));
    }

    #[test]
    fn fields_are_trimmed_and_must_be_finite_plain_decimals() {
        let span = span_of("T1", " 1.5 ", "2").unwrap();
        assert_eq!((span.t0, span.t1), (1.5, 2.0));
        for bad in ["inf", "nan", "1,5", ""] {
            assert_eq!(
                span_of("T1", "0", bad),
                Err(SpanError::NotANumber {
                    start: false,
                    text: bad.to_owned()
                })
            );
        }
    }
}
