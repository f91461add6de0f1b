//! The order sweep (method §9): the trial analysed at every order of [`SWEEP_ORDERS`]
//! and the current one, like the paper's Tables 3–5, and the order to recommend.

use std::sync::Arc;

use rayon::prelude::*;

use crate::report::recommended_order;
use crate::settings::SWEEP_ORDERS;
use crate::{CorrectedTrial, Report, Settings, analyze};

/// Up to this many measurements the sweep analyses its orders side by side: each
/// analysis then holds at most a few hundred megabytes.
const OVERLAP_ORDERS_UP_TO: usize = 2_000_000;

/// One order's outcome: its statistics and verdicts. The windows of the orders
/// analysed for the sweep are dropped once pooled, or a copy of a day's residuals
/// would be held per order; the current order's report is the caller's own.
pub struct SweepColumn {
    pub order: usize,
    pub outcome: Result<Arc<Report>, String>,
}

/// Results of the sweep for the settings it was computed with.
pub struct Sweep {
    pub settings: Settings,
    pub columns: Vec<SweepColumn>,
    /// Among [`SWEEP_ORDERS`] (method §9 validity and lack of fit).
    pub recommended: Option<usize>,
}

/// Analyses the trial at each sweep order (and the current one). `current`, a report
/// already computed for `settings`, is used for its order rather than analysed again.
#[must_use]
pub fn compute_sweep(
    corrected: &CorrectedTrial,
    settings: &Settings,
    current: Option<&Arc<Report>>,
) -> Sweep {
    sweep_over(corrected, settings, SWEEP_ORDERS, current)
}

/// `orders` and the order of `settings`, ascending: the columns of a sweep.
#[must_use]
pub fn orders_with_current(settings: &Settings, orders: impl IntoIterator<Item = usize>) -> Vec<usize> {
    let mut orders: Vec<usize> = orders.into_iter().collect();
    if !orders.contains(&settings.order) {
        orders.push(settings.order);
        orders.sort_unstable();
    }
    orders
}

/// [`compute_sweep`] over the given orders (and the current one).
#[must_use]
pub fn sweep_over(
    corrected: &CorrectedTrial,
    settings: &Settings,
    orders: impl IntoIterator<Item = usize>,
    current: Option<&Arc<Report>>,
) -> Sweep {
    let orders = orders_with_current(settings, orders);
    let column = |order: usize| {
        let mut s = settings.clone();
        s.order = order;
        let outcome = match current.filter(|r| r.settings == s) {
            Some(report) => Ok(Arc::clone(report)),
            None => analyze(corrected, &s)
                .map(|mut report| {
                    report.windows = Vec::new();
                    Arc::new(report)
                })
                .map_err(|e| e.to_string()),
        };
        SweepColumn { order, outcome }
    };
    // One analysis of a small trial leaves a core idle at times (a few large pooling
    // tasks end it), so the orders overlap; a large trial keeps both cores busy within
    // one analysis, and analysing one order at a time holds one order's residuals.
    let columns: Vec<SweepColumn> = if corrected.measurement_count() <= OVERLAP_ORDERS_UP_TO {
        orders.into_par_iter().map(column).collect()
    } else {
        orders.into_iter().map(column).collect()
    };
    let recommended = recommended_order(columns.iter().filter_map(|c| {
        let report = c.outcome.as_ref().ok()?;
        SWEEP_ORDERS
            .contains(&c.order)
            .then_some((c.order, report.as_ref()))
    }));
    Sweep {
        settings: settings.clone(),
        columns,
        recommended,
    }
}
