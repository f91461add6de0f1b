//! method §10.7: the identifiability rule, which drops the time bias or the range gain
//! when the trial cannot separate it from the offsets.

use nalgebra::{DMatrix, DVector};

use super::weighted_sums::{WeightedSums, kept_indices};
use super::{DroppedTerm, GAIN, TAU, TERMS, Term};

/// method §10.7: drops τ or ζ while the smaller ι is below 1. Returns the dropped terms
/// in order and the last ι computed for τ and ζ.
pub(super) fn identify(
    sums: &WeightedSums,
    kept: &mut [bool; TERMS],
) -> (Vec<DroppedTerm>, [Option<f64>; TERMS]) {
    let mut dropped = Vec::new();
    let mut idents = [None; TERMS];
    loop {
        let indices = kept_indices(*kept);
        let normal = sums.normal_of(&indices);
        let mut worst: Option<(usize, f64, bool)> = None;
        // ζ first, so that it wins a tie.
        for j in [GAIN, TAU] {
            if !kept[j] {
                continue;
            }
            let a = indices.iter().position(|&i| i == j).unwrap_or(0);
            let others: Vec<usize> = (0..indices.len()).filter(|&b| b != a).collect();
            let n_jj = normal[(a, a)];
            let explained = if others.is_empty() {
                0.0
            } else {
                let sub = normal.select_rows(&others).select_columns(&others);
                let column = DVector::from_iterator(others.len(), others.iter().map(|&b| normal[(b, a)]));
                explained_by(sub, &column)
            };
            let schur = n_jj - explained;
            let e_j = if j == TAU { sums.noise_tau } else { sums.noise_gain };
            let noise_bound = 10.0 * e_j >= 0.01 * n_jj;
            let limit = (10.0 * e_j).max(0.01 * n_jj);
            // A regressor that is 0 everywhere (an order-0 fit has no rates) and
            // carries no noise either: nothing to identify.
            let iota = if limit > 0.0 { schur / limit } else { 0.0 };
            idents[j] = Some(iota);
            if worst.is_none_or(|(_, w, _)| iota < w) {
                worst = Some((j, iota, noise_bound));
            }
        }
        match worst {
            Some((j, iota, noise_bound)) if !(iota >= 1.0) => {
                kept[j] = false;
                let term = Term::ALL[j];
                let kind = if noise_bound {
                    "within reference-fit noise"
                } else {
                    "collinear with the other terms"
                };
                dropped.push(DroppedTerm {
                    term,
                    why: format!("{} ({kind})", term.drop_reason()),
                });
            }
            _ => return (dropped, idents),
        }
    }
}

/// N_jK·N_KK⁻¹·N_Kj: the part of a term's weighted sum of squares the other terms
/// explain. When the other terms are themselves degenerate (a regressor that is 0
/// everywhere), N_KK is singular and the pseudo-inverse gives the same projection.
fn explained_by(others: DMatrix<f64>, column: &DVector<f64>) -> f64 {
    if let Some(c) = others.clone().cholesky() {
        return column.dot(&c.solve(column));
    }
    let scale = others.diagonal().iter().copied().fold(0.0, f64::max);
    others
        .pseudo_inverse(1e-12 * scale)
        .map_or(f64::NAN, |inverse| column.dot(&(inverse * column)))
}
