//! Approximate equality for the core's unit tests, defined once: a relative error and
//! a closeness check relative to the expected value, and an absolute one.

/// |a − b| relative to |b|, the expected value (guarded against b = 0).
pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Whether `a` is within `rel` of `b`, relative to |b|, the expected value.
pub(crate) fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Whether `a` is strictly within `tolerance` of `b`.
pub(crate) fn within(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() < tolerance
}
