//! method §10.6: the weighted sums of the error model's equations (the normal
//! equations and their solve) and the residual variances that weigh pass 2.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::equations::{Equation, WindowEquations};
use super::{GAIN, RATE_OFFSET, TAU, TERMS, Term};

/// Windows summed per task: each task sums its windows' equations in order, and the
/// tasks' sums are added in window order, so a sum is the same on any number of cores.
const WINDOWS_PER_TASK: usize = 64;

/// Σ over all windows of `part`, a task's sums over its windows' equations.
pub(super) fn summed<const N: usize>(
    windows: &[WindowEquations<'_>],
    part: impl Fn(&mut [f64; N], &Equation) + Sync,
) -> [f64; N] {
    let parts: Vec<[f64; N]> = windows
        .par_chunks(WINDOWS_PER_TASK)
        .map(|chunk| {
            let mut sums = [0.0; N];
            for w in chunk {
                w.for_each_equation(|e| part(&mut sums, e));
            }
            sums
        })
        .collect();
    let mut total = [0.0; N];
    for sums in &parts {
        for (t, v) in total.iter_mut().zip(sums) {
            *t += v;
        }
    }
    total
}

/// The kept terms' indices, in term order.
pub(super) fn kept_indices(kept: [bool; TERMS]) -> Vec<usize> {
    (0..TERMS).filter(|&j| kept[j]).collect()
}

/// The sums of one weighting: N = Σ w x xᵀ and Σ w x ξ over all six terms (a set of
/// kept terms reads its rows and columns, the same sums), and E_τ, E_ζ of method §10.7.
/// One pass over the equations serves the identifiability rule and the solve.
pub(super) struct WeightedSums {
    pub(super) weights: [f64; 4],
    pub(super) normal: [[f64; TERMS]; TERMS],
    pub(super) rhs: [f64; TERMS],
    pub(super) noise_tau: f64,
    pub(super) noise_gain: f64,
}

impl WeightedSums {
    pub(super) fn of(equations: &[WindowEquations<'_>], weights: &[f64; 4]) -> Self {
        const RHS: usize = TERMS * TERMS;
        const NOISE: usize = RHS + TERMS;
        let sums = summed::<{ NOISE + 2 }>(equations, |sums, e| {
            let w = weights[e.kind.index()];
            let (entries, count) = e.nonzero();
            let entries = &entries[..count];
            for &(a, xa) in entries {
                sums[RHS + a] += w * xa * e.xi;
                for &(b, xb) in entries {
                    sums[a * TERMS + b] += w * xa * xb;
                }
            }
            sums[NOISE] += w * e.v_tau;
            sums[NOISE + 1] += w * e.v_gain;
        });
        WeightedSums {
            weights: *weights,
            normal: std::array::from_fn(|a| std::array::from_fn(|b| sums[a * TERMS + b])),
            rhs: std::array::from_fn(|a| sums[RHS + a]),
            noise_tau: sums[NOISE],
            noise_gain: sums[NOISE + 1],
        }
    }

    /// N over the kept terms' indices.
    pub(super) fn normal_of(&self, kept: &[usize]) -> DMatrix<f64> {
        DMatrix::from_fn(kept.len(), kept.len(), |a, b| self.normal[kept[a]][kept[b]])
    }

    /// β̂ over all six terms (0 for dropped ones); `None` when N does not factor.
    pub(super) fn solve(&self, kept: [bool; TERMS]) -> Option<[f64; TERMS]> {
        let indices = kept_indices(kept);
        let rhs = DVector::from_fn(indices.len(), |a, _| self.rhs[indices[a]]);
        let solution = self.normal_of(&indices).cholesky()?.solve(&rhs);
        let mut beta = [0.0; TERMS];
        for (a, &j) in indices.iter().enumerate() {
            beta[j] = solution[a];
        }
        Some(beta)
    }
}

/// n_p − k_p for each kind of equation; `None` for a kind without equations.
pub(super) fn kind_dof(
    equations: &[WindowEquations<'_>],
    kept: [bool; TERMS],
    fitted_rates: bool,
) -> [Option<usize>; 4] {
    let count = |terms: &[usize]| terms.iter().filter(|&&j| kept[j]).count();
    let k = [
        count(&[Term::RangeOffset as usize, GAIN, TAU]),
        count(&[Term::AzimuthOffset as usize, TAU]),
        count(&[Term::ElevationOffset as usize, TAU]),
        count(&[RATE_OFFSET]) + usize::from(fitted_rates && kept[TAU]),
    ];
    let mut n = [0usize; 4];
    for w in equations {
        w.for_each_equation(|e| n[e.kind.index()] += 1);
    }
    [0, 1, 2, 3].map(|p| (n[p] > 0).then(|| n[p].saturating_sub(k[p])))
}

/// s_p² = Σ e²/(n_p − k_p); `None` when any is 0 or has no degrees of freedom.
pub(super) fn residual_variances(
    equations: &[WindowEquations<'_>],
    beta: &[f64; TERMS],
    dof: &[Option<usize>; 4],
) -> Option<[f64; 4]> {
    let sums = squared_residuals_per_kind(equations, beta);
    let mut out = [0.0; 4];
    for p in 0..4 {
        let Some(dof) = dof[p] else {
            continue;
        };
        out[p] = sums[p] / dof as f64;
        if dof == 0 || !(out[p] > 0.0) {
            return None;
        }
    }
    Some(out)
}

fn squared_residuals_per_kind(equations: &[WindowEquations<'_>], beta: &[f64; TERMS]) -> [f64; 4] {
    summed(equations, |sums, e| {
        let fitted: f64 = e.x().iter().zip(beta).map(|(x, b)| x * b).sum();
        sums[e.kind.index()] += (e.xi - fitted).powi(2);
    })
}
