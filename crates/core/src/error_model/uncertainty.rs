//! method §10.8: the uncertainty of the error model's terms: the sandwich variance of
//! the sensor's own noise and of the reference fit's error, Satterthwaite's degrees of
//! freedom, the tests and verdicts.

use rayon::prelude::*;

use crate::fit::MAX_TERMS;
use crate::stats::Verdict;
use crate::stats::distributions::{t_quantile, t_two_sided_p};

use super::equations::{EquationKind, FitDerivative, WindowEquations};
use super::weighted_sums::{WeightedSums, kept_indices, summed};
use super::{TERMS, TermEstimate, TermTest};

/// Each term's place among `kept` (term indices in order), `None` for the others.
fn places_of(kept: &[usize]) -> [Option<usize>; TERMS] {
    let mut places = [None; TERMS];
    for (a, &j) in kept.iter().enumerate() {
        places[j] = Some(a);
    }
    places
}

/// method §10.8: V = N⁻¹(Σ O_p + Σ F_k,w)N⁻¹, SE, Satterthwaite ν, t, interval, verdict.
pub(super) fn uncertainty(
    equations: &[WindowEquations<'_>],
    sums: &WeightedSums,
    s2: &[f64; 4],
    kept: [bool; TERMS],
    beta: &[f64; TERMS],
    dof: &[Option<usize>; 4],
) -> [Option<TermEstimate>; TERMS] {
    let indices = kept_indices(kept);
    let k = indices.len();
    let weights = &sums.weights;
    let Some(inverse) = sums.normal_of(&indices).cholesky().map(|c| c.inverse()) else {
        return [None; TERMS];
    };
    let inverse: [[f64; TERMS]; TERMS] =
        std::array::from_fn(|a| std::array::from_fn(|b| if a < k && b < k { inverse[(a, b)] } else { 0.0 }));
    // Only the diagonal of V and of each part of it are needed: the standard errors
    // and Satterthwaite's sum of squared parts. (N⁻¹ X N⁻¹)_aa = n_aᵀ X n_a, n_a the
    // a-th column of N⁻¹.
    let mut variance_diagonal = [0.0; TERMS];
    let mut satterthwaite = [0.0; TERMS];
    let mut add_part = |diagonal: [f64; TERMS], dof: f64| {
        for a in 0..k {
            variance_diagonal[a] += diagonal[a];
            satterthwaite[a] += diagonal[a] * diagonal[a] / dof;
        }
    };
    // Own noise, per kind: XᵀX of every kind in one pass over the equations, its
    // lower triangle summed (the same sums in the same order) and mirrored.
    let places = places_of(&indices);
    let xtx_of_kind = summed::<{ 4 * TERMS * TERMS }>(equations, |sums, e| {
        let xtx = &mut sums[e.kind.index() * TERMS * TERMS..][..TERMS * TERMS];
        let (entries, count) = e.nonzero();
        let entries = &entries[..count];
        for (i, &(ja, xa)) in entries.iter().enumerate() {
            let Some(a) = places[ja] else { continue };
            // Entries are in term order, so those up to i are the ones at or before a.
            for &(jb, xb) in &entries[..=i] {
                if let Some(b) = places[jb] {
                    xtx[a * TERMS + b] += xa * xb;
                }
            }
        }
    });
    for kind in EquationKind::ALL {
        let p = kind.index();
        let Some(kind_dof) = dof[p] else {
            continue;
        };
        let lower = &xtx_of_kind[p * TERMS * TERMS..][..TERMS * TERMS];
        let xtx: [[f64; TERMS]; TERMS] =
            std::array::from_fn(|a| std::array::from_fn(|b| lower[a.max(b) * TERMS + a.min(b)]));
        let factor = weights[p] * weights[p] * s2[p];
        let diagonal = std::array::from_fn(|a| {
            let column = &inverse.map(|row| row[a]);
            let quadratic: f64 = (0..k)
                .map(|b| column[b] * (0..k).map(|c| xtx[b][c] * column[c]).sum::<f64>())
                .sum();
            quadratic * factor
        });
        add_part(diagonal, kind_dof as f64);
    }
    // Reference-fit error, per window and fitted quantity: F = σ² M (AᵀA)⁻¹ Mᵀ =
    // σ² WᵀW with W = G⁻¹Mᵀ, so n_aᵀ F n_a = σ² ‖W n_a‖². Windows on every core, their
    // parts added in window order.
    let parts: Vec<Vec<[f64; TERMS]>> = equations
        .par_iter()
        .map(|w| window_fit_parts(w, weights, &indices, &inverse))
        .collect();
    for (w, window_parts) in equations.iter().zip(parts) {
        for diagonal in window_parts {
            add_part(diagonal, w.facts.dof);
        }
    }
    let mut out = [None; TERMS];
    for (a, &j) in indices.iter().enumerate() {
        let v = variance_diagonal[a];
        let value = beta[j];
        if !(v > 0.0) {
            out[j] = Some(TermEstimate {
                value,
                test: None,
                verdict: Verdict::Undetermined,
            });
            continue;
        }
        let denominator = satterthwaite[a];
        let dof = if denominator > 0.0 {
            v * v / denominator
        } else {
            f64::INFINITY
        };
        let std_error = v.sqrt();
        let t = value / std_error;
        let half_width = t_quantile(0.975, dof) * std_error;
        let verdict = Verdict::from_t(t, t_quantile(1.0 - 0.005, dof), t_quantile(1.0 - 0.0005, dof));
        out[j] = Some(TermEstimate {
            value,
            test: Some(TermTest {
                std_error,
                dof,
                ci95_low: value - half_width,
                ci95_high: value + half_width,
                t,
                p_value: t_two_sided_p(t, dof),
            }),
            verdict,
        });
    }
    out
}

/// The diagonal of one window's reference-fit parts of V, one per fitted quantity
/// with equations and noise (method §10.8).
fn window_fit_parts(
    w: &WindowEquations<'_>,
    weights: &[f64; 4],
    indices: &[usize],
    inverse: &[[f64; TERMS]; TERMS],
) -> Vec<[f64; TERMS]> {
    let k = indices.len();
    let window = &w.facts;
    let terms = window.system.order + 1;
    // M of every fitted quantity (k rows of L + 1) in one pass over the equations,
    // each entry summed in equation order as one pass per quantity would.
    let mut m_of = vec![0.0; EquationKind::ALL.len() * k * terms];
    let mut any = [false; EquationKind::ALL.len()];
    let places = places_of(indices);
    // A measurement's position equations share one g: built once for them.
    let mut built_for: Option<FitDerivative> = None;
    let mut g = [0.0; MAX_TERMS];
    w.for_each_equation(|e| {
        let quantity = e.g.quantity.index();
        any[quantity] = true;
        let m = &mut m_of[quantity * k * terms..][..k * terms];
        let wi = weights[e.kind.index()];
        if !built_for.is_some_and(|d| d.same_vector(&e.g)) {
            g = e.g.vector(window.system);
            built_for = Some(e.g);
        }
        let (entries, count) = e.nonzero();
        for &(j, xj) in &entries[..count] {
            let Some(a) = places[j] else { continue };
            for (entry, &gc) in m[a * terms..][..terms].iter_mut().zip(&g) {
                *entry += wi * xj * gc;
            }
        }
    });
    let mut parts = Vec::new();
    for quantity in EquationKind::ALL {
        let variance = window.variance[quantity.index()];
        if !any[quantity.index()] || variance == 0.0 {
            continue;
        }
        let m = &m_of[quantity.index() * k * terms..][..k * terms];
        let whitened: Vec<[f64; MAX_TERMS]> = m
            .chunks_exact(terms)
            .map(|row| w.whitener.whitened(row))
            .collect();
        parts.push(std::array::from_fn(|a| {
            if a >= k {
                return 0.0;
            }
            let norm2: f64 = (0..terms)
                .map(|c| {
                    let y: f64 = (0..k).map(|b| whitened[b][c] * inverse[b][a]).sum();
                    y * y
                })
                .sum();
            norm2 * variance
        }));
    }
    parts
}
