//! Polynomial reference fit by Cholesky-solved normal equations (method §4).

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector};

use crate::trial::{Sample, Series};
use crate::window::Window;

/// The scaled time axis of a window: u = (t − t_c) / h maps the window to [−1, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScale {
    pub centre_s: f64,
    pub half_span_s: f64,
}

impl TimeScale {
    /// method §4: t_c = (t_a + t_b)/2, h = (t_b − t_a)/2.
    #[must_use]
    pub fn of_window(t_start: f64, t_end: f64) -> Self {
        TimeScale {
            centre_s: f64::midpoint(t_start, t_end),
            half_span_s: (t_end - t_start) / 2.0,
        }
    }

    #[must_use]
    pub fn u(&self, time_s: f64) -> f64 {
        (time_s - self.centre_s) / self.half_span_s
    }
}

/// p̂(t) = Σ c_j u^j (method §4).
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    pub scale: TimeScale,
    pub coefficients: Vec<f64>,
}

impl Polynomial {
    /// The same polynomial plus `offset`.
    fn offset_by(mut self, offset: f64) -> Self {
        if let Some(constant) = self.coefficients.first_mut() {
            *constant += offset;
        }
        self
    }

    #[must_use]
    pub fn value(&self, time_s: f64) -> f64 {
        let u = self.scale.u(time_s);
        self.coefficients.iter().rev().fold(0.0, |acc, &c| acc * u + c)
    }

    /// dp̂/dt = (1/h) Σ j c_j u^(j−1) (paper Eq. 3).
    #[must_use]
    pub fn rate(&self, time_s: f64) -> f64 {
        let u = self.scale.u(time_s);
        let derivative = self
            .coefficients
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (j, &c)| acc * u + j as f64 * c);
        derivative / self.scale.half_span_s
    }
}

/// The three reference fits of one window (method §4). Azimuth and elevation in radians.
#[derive(Debug, Clone)]
pub struct WindowFit {
    pub system: NormalSystem,
    pub range_m: Polynomial,
    /// Fitted to the unwrapped azimuths; may leave [0, 2π).
    pub azimuth_rad: Polynomial,
    pub elevation_rad: Polynomial,
}

impl WindowFit {
    /// Fits the window's reference points; `None` when the normal equations do not factor.
    #[must_use]
    pub fn new(reference: &Series, window: &Window, order: usize) -> Option<Self> {
        let points = &reference.samples[window.first..=window.last];
        Self::from_points(points, TimeScale::of_window(window.t_start, window.t_end), order)
    }

    /// Fits the given reference points on the window's time axis.
    #[must_use]
    pub fn from_points(points: &[Sample], scale: TimeScale, order: usize) -> Option<Self> {
        WindowSums::of(points, scale, order + 1).fit(order)
    }

    /// (r̂, θ̂, φ̂) at one time, the same numbers as each polynomial's `value`: the
    /// scaled time once and the three Horner chains side by side (residuals of every
    /// covered measurement need all three).
    #[must_use]
    pub fn values_at(&self, time_s: f64) -> [f64; 3] {
        self.values_at_lanes([time_s])[0]
    }

    /// [`Self::values_at`] at `N` times: their Horner chains side by side, as one
    /// time's three alone wait on each other's latency.
    #[must_use]
    pub fn values_at_lanes<const N: usize>(&self, times_s: [f64; N]) -> [[f64; 3]; N] {
        let u = times_s.map(|t| self.range_m.scale.u(t));
        let coefficients = self
            .range_m
            .coefficients
            .iter()
            .zip(&self.azimuth_rad.coefficients)
            .zip(&self.elevation_rad.coefficients);
        let mut values = [[0.0; 3]; N];
        for ((&cr, &ca), &ce) in coefficients.rev() {
            for (v, u) in values.iter_mut().zip(u) {
                *v = [v[0] * u + cr, v[1] * u + ca, v[2] * u + ce];
            }
        }
        values
    }

    /// The fit at `order` and the same points fitted at `order + 2` (method §9's lack of
    /// fit; `None` when there are fewer than L + 4 points or it does not factor). Both
    /// come from one pass over the points: the lower order's sums are the leading block
    /// of the higher order's.
    #[must_use]
    pub fn with_refit(points: &[Sample], scale: TimeScale, order: usize) -> Option<(Self, Option<Self>)> {
        let refit_wanted = points.len() >= order + 4;
        let sums = WindowSums::of(points, scale, if refit_wanted { order + 3 } else { order + 1 });
        let fit = sums.fit(order)?;
        let refit = refit_wanted.then(|| sums.fit(order + 2)).flatten();
        Some((fit, refit))
    }
}

/// AᵀA and Aᵀy (range, unwrapped azimuth, elevation) of a window's reference points,
/// up to `terms` columns; any order below shares them as the leading block.
struct WindowSums {
    scale: TimeScale,
    points: usize,
    terms: usize,
    normal: [[f64; MAX_TERMS]; MAX_TERMS],
    /// Aᵀ(y − y₀), y₀ the first point's values (`offsets`).
    rhs: [[f64; MAX_TERMS]; 3],
    offsets: [f64; 3],
}

impl WindowSums {
    fn of(points: &[Sample], scale: TimeScale, terms: usize) -> Self {
        let terms = terms.min(MAX_TERMS);
        // The fit's rounding error grows with the size of the values fitted: a range of
        // 17 km fitted as it is came out up to 3e-9 m from the exact least-squares
        // values, above method §7's tolerance on a residual. Fitted as the change from
        // the first point it is far smaller; the constant term takes the first point
        // back. (The first azimuth is the unwrapped series' first, unchanged.)
        let offsets = points
            .first()
            .map_or([0.0; 3], |p| [p.range_m, p.azimuth_rad, p.elevation_rad]);
        // AᵀA is a Hankel matrix, (AᵀA)_kl = Σ u^(k+l): 2·terms − 1 power sums per
        // point instead of a product per matrix entry.
        let mut sums = PointSums {
            scale,
            terms,
            power_sums: [0.0; 2 * MAX_TERMS - 1],
            rhs: [[0.0; MAX_TERMS]; 3],
            offsets,
            azimuths: AzimuthUnwrapper::default(),
        };
        let mut groups = points.chunks_exact(4);
        for group in &mut groups {
            sums.add::<4>(group);
        }
        for point in groups.remainder() {
            sums.add::<1>(std::slice::from_ref(point));
        }
        let PointSums { power_sums, rhs, .. } = sums;
        let mut normal = [[0.0; MAX_TERMS]; MAX_TERMS];
        for (k, row) in normal.iter_mut().enumerate().take(terms) {
            for (l, entry) in row.iter_mut().enumerate().take(k + 1) {
                *entry = power_sums[k + l];
            }
        }
        WindowSums {
            scale,
            points: points.len(),
            terms,
            normal,
            rhs,
            offsets,
        }
    }

    fn fit(&self, order: usize) -> Option<WindowFit> {
        let terms = order + 1;
        if terms > self.terms {
            return None;
        }
        let system = NormalSystem::factor(&self.normal, self.points, order, self.scale)?;
        let [range_m, azimuth_rad, elevation_rad] =
            std::array::from_fn(|p| system.solve(&self.rhs[p]).offset_by(self.offsets[p]));
        Some(WindowFit {
            system,
            range_m,
            azimuth_rad,
            elevation_rad,
        })
    }
}

/// The running power sums Σu^k and right-hand sides Σu^k·(y − y₀) of a window's points.
struct PointSums {
    scale: TimeScale,
    terms: usize,
    power_sums: [f64; 2 * MAX_TERMS - 1],
    rhs: [[f64; MAX_TERMS]; 3],
    offsets: [f64; 3],
    azimuths: AzimuthUnwrapper,
}

impl PointSums {
    /// Adds `N` points: their power chains (each serial) side by side, each sum's
    /// terms added point after point, so the sums are those of one point at a time.
    fn add<const N: usize>(&mut self, group: &[Sample]) {
        let u: [f64; N] = std::array::from_fn(|s| self.scale.u(group[s].time_s));
        let values: [[f64; 3]; N] = std::array::from_fn(|s| {
            let point = &group[s];
            [
                point.range_m - self.offsets[0],
                self.azimuths.next(point.azimuth_rad) - self.offsets[1],
                point.elevation_rad - self.offsets[2],
            ]
        });
        let mut power = [1.0; N];
        for k in 0..self.terms {
            for s in 0..N {
                self.power_sums[k] += power[s];
                for (sums, value) in self.rhs.iter_mut().zip(values[s]) {
                    sums[k] += power[s] * value;
                }
                power[s] *= u[s];
            }
        }
        for sum in &mut self.power_sums[self.terms..2 * self.terms - 1] {
            for s in 0..N {
                *sum += power[s];
                power[s] *= u[s];
            }
        }
    }
}

/// The Cholesky factor of a window's normal matrix AᵀA, shared by its three fits. The
/// design matrix A itself is not kept: a day's recording has hundreds of thousands of
/// windows, and A is rebuilt row by row from the times when a fit needs it.
#[derive(Debug, Clone)]
pub struct NormalSystem {
    pub scale: TimeScale,
    pub order: usize,
    cholesky: nalgebra::Cholesky<f64, nalgebra::Dyn>,
}

impl NormalSystem {
    /// Builds A (A_ij = u_i^j) and factors AᵀA. `None` when AᵀA is not positive definite.
    #[must_use]
    pub fn new(times_s: &[f64], order: usize) -> Option<Self> {
        let (&first, &last) = (times_s.first()?, times_s.last()?);
        Self::with_scale(times_s, order, TimeScale::of_window(first, last))
    }

    /// [`NormalSystem::new`] on a given time axis: a robust refit (method §10.9) keeps the
    /// window's t_c and h when points leave it.
    #[must_use]
    pub fn with_scale(times_s: &[f64], order: usize, scale: TimeScale) -> Option<Self> {
        if order >= MAX_TERMS {
            return None;
        }
        let terms = order + 1;
        let mut normal = [[0.0; MAX_TERMS]; MAX_TERMS];
        for &t in times_s {
            let row = design_row(scale.u(t), terms);
            for k in 0..terms {
                for l in 0..=k {
                    normal[k][l] += row[k] * row[l];
                }
            }
        }
        Self::factor(&normal, times_s.len(), order, scale)
    }

    /// Factors the leading (L + 1) block of `normal` (lower triangle filled); `None`
    /// with no more points than terms, or when it is not positive definite.
    fn factor(
        normal: &[[f64; MAX_TERMS]; MAX_TERMS],
        points: usize,
        order: usize,
        scale: TimeScale,
    ) -> Option<Self> {
        if points <= order || order >= MAX_TERMS || !(scale.half_span_s > 0.0) {
            return None;
        }
        let terms = order + 1;
        let matrix = DMatrix::<f64>::from_fn(terms, terms, |k, l| normal[k.max(l)][k.min(l)]);
        let cholesky = matrix.cholesky()?;
        Some(NormalSystem {
            scale,
            order,
            cholesky,
        })
    }

    /// The polynomial whose coefficients solve AᵀA c = `rhs` (its first L + 1 entries).
    fn solve(&self, rhs: &[f64; MAX_TERMS]) -> Polynomial {
        // In place, and the vector's buffer becomes the coefficients: `solve` copies
        // its argument first, and collecting copied the solution (three allocations
        // per parameter and window, where one is kept).
        let mut solution = DVector::<f64>::from_column_slice(&rhs[..=self.order]);
        self.cholesky.solve_mut(&mut solution);
        Polynomial {
            scale: self.scale,
            coefficients: solution.data.into(),
        }
    }

    /// Least-squares polynomial for `values` at `times_s`, the times the system was
    /// built from.
    #[must_use]
    pub fn fit(&self, times_s: &[f64], values: &[f64]) -> Polynomial {
        let terms = self.order + 1;
        // As the change from the first value, as a window's fits are (`WindowSums`).
        let offset = values.first().copied().unwrap_or(0.0);
        let mut rhs = [0.0; MAX_TERMS];
        for (&t, &y) in times_s.iter().zip(values) {
            let row = design_row(self.scale.u(t), terms);
            for k in 0..terms {
                rhs[k] += row[k] * (y - offset);
            }
        }
        self.solve(&rhs).offset_by(offset)
    }

    /// φ(u) at the scaled time of `time_s`; entries past L are zero.
    #[must_use]
    pub fn basis(&self, time_s: f64) -> [f64; MAX_TERMS] {
        let u = self.scale.u(time_s);
        let mut phi = [0.0; MAX_TERMS];
        let mut power = 1.0;
        for entry in phi.iter_mut().take(self.order + 1) {
            *entry = power;
            power *= u;
        }
        phi
    }

    /// φ'(u) = (0, 1, 2u, …, L·u^(L−1)) at the scaled time of `time_s` (method §10.5).
    #[must_use]
    pub fn basis_slope(&self, time_s: f64) -> [f64; MAX_TERMS] {
        let u = self.scale.u(time_s);
        let mut out = [0.0; MAX_TERMS];
        let mut power = 1.0;
        for (j, entry) in out.iter_mut().enumerate().take(self.order + 1).skip(1) {
            *entry = j as f64 * power;
            power *= u;
        }
        out
    }

    /// G⁻¹v by forward substitution, for a vector of L + 1 entries (the rest ignored
    /// and returned as 0).
    #[must_use]
    pub fn whitened_of(&self, v: &[f64; MAX_TERMS]) -> [f64; MAX_TERMS] {
        // Only the lower triangle of `l_dirty` holds G; the upper one is never read.
        let g = self.cholesky.l_dirty();
        let mut x = [0.0; MAX_TERMS];
        for i in 0..=self.order {
            let mut rest = v[i];
            for j in 0..i {
                rest -= g[(i, j)] * x[j];
            }
            x[i] = rest / g[(i, i)];
        }
        x
    }
}

/// G⁻¹ of one window, formed once for the many vectors a window whitens (every
/// measurement's φ in method §9's leverages and loadings): a product per vector where
/// forward substitution needs a division per term (a tenth of a whole analysis).
pub struct Whitener {
    scale: TimeScale,
    terms: usize,
    /// Lower triangle of G⁻¹, row by row, packed: (L + 1)(L + 2)/2 numbers rather than
    /// a fixed square (an error model keeps one per window and sensor).
    lower: Vec<f64>,
}

impl Whitener {
    /// Row i of G⁻¹'s lower triangle: its first i + 1 entries.
    fn rows(&self) -> impl Iterator<Item = &[f64]> {
        (0..self.terms).map(|i| &self.lower[i * (i + 1) / 2..][..=i])
    }

    /// ‖G⁻¹φ(u)‖² at the scaled time of `time_s`: row i of G⁻¹ holds the coefficients
    /// of a polynomial in u (the window's i-th orthonormal one), evaluated by Horner's
    /// rule, so φ is never built.
    #[must_use]
    pub fn norm2_at(&self, time_s: f64) -> f64 {
        self.norm2_of_lanes([time_s])[0]
    }

    /// [`Self::norm2_at`] of each time, the same bits: four times at once, their
    /// Horner chains side by side, so one chain's latency does not stall the next (a
    /// tenth of a re-analysis took these one by one).
    #[must_use]
    pub fn norm2_each(&self, times: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(times.len());
        let mut chunks = times.chunks_exact(4);
        for chunk in &mut chunks {
            out.extend_from_slice(&self.norm2_of_lanes::<4>(std::array::from_fn(|s| chunk[s])));
        }
        out.extend(chunks.remainder().iter().map(|&t| self.norm2_at(t)));
        out
    }

    /// [`Self::norm2_at`] of `N` times, their Horner chains side by side.
    fn norm2_of_lanes<const N: usize>(&self, times_s: [f64; N]) -> [f64; N] {
        let u = times_s.map(|t| self.scale.u(t));
        let mut norm2 = [0.0; N];
        for row in self.rows() {
            let mut x = [0.0; N];
            for &g in row.iter().rev() {
                for s in 0..N {
                    x[s] = x[s] * u[s] + g;
                }
            }
            for s in 0..N {
                norm2[s] += x[s] * x[s];
            }
        }
        norm2
    }

    /// Σ of [`Self::norm2_each`], added in order from 0, without keeping the norms.
    #[must_use]
    pub fn norm2_sum(&self, times: &[f64]) -> f64 {
        let mut sum = 0.0;
        let mut chunks = times.chunks_exact(4);
        for chunk in &mut chunks {
            for norm2 in self.norm2_of_lanes::<4>(std::array::from_fn(|s| chunk[s])) {
                sum += norm2;
            }
        }
        for &t in chunks.remainder() {
            sum += self.norm2_at(t);
        }
        sum
    }

    /// G⁻¹v for a vector of at least L + 1 entries (the rest ignored; entries past L
    /// of the result are 0).
    #[must_use]
    pub fn whitened(&self, v: &[f64]) -> [f64; MAX_TERMS] {
        let mut x = [0.0; MAX_TERMS];
        for (x, row) in x.iter_mut().zip(self.rows()) {
            *x = row.iter().zip(v).map(|(g, v)| g * v).sum();
        }
        x
    }

    /// ‖G⁻¹v‖² for a vector of L + 1 entries (the rest ignored).
    #[must_use]
    pub fn norm2_of(&self, v: &[f64; MAX_TERMS]) -> f64 {
        let mut norm2 = 0.0;
        for row in self.rows() {
            let x: f64 = row.iter().zip(v).map(|(g, v)| g * v).sum();
            norm2 += x * x;
        }
        norm2
    }
}

impl NormalSystem {
    /// G⁻¹ by forward substitution on each unit vector.
    #[must_use]
    pub fn whitener(&self) -> Whitener {
        let terms = self.order + 1;
        // G read from the factor's column-major storage: indexing the matrix per term
        // was most of forming G⁻¹ for a window of a few hundred points, and copying it
        // into a fixed square first cleared 4.6 kB per window.
        let factor = self.cholesky.l_dirty();
        let rows = factor.nrows();
        let g = factor.as_slice();
        let at = |i: usize, j: usize| g[j * rows + i];
        let mut lower = vec![0.0; terms * (terms + 1) / 2];
        // Entries of `x` are written before they are read, column after column, so one
        // buffer serves every column without clearing.
        let mut x = [0.0; MAX_TERMS];
        for column in 0..terms {
            // Forward substitution on the unit vector e_column, as `whitened_of` does,
            // from row `column` on: above it the solution is +0, and a +0 term leaves
            // each sum below unchanged, so the entries are the same numbers.
            for i in column..terms {
                let mut rest = if i == column { 1.0 } else { 0.0 };
                for (j, &xj) in x.iter().enumerate().take(i).skip(column) {
                    rest -= at(i, j) * xj;
                }
                x[i] = rest / at(i, i);
                lower[i * (i + 1) / 2 + column] = x[i];
            }
        }
        Whitener {
            scale: self.scale,
            terms,
            lower,
        }
    }
}

/// One row of the design matrix A: u^j for j = 0..terms (method §4), each power the
/// previous one times u.
fn design_row(u: f64, terms: usize) -> [f64; MAX_TERMS] {
    let mut row = [0.0; MAX_TERMS];
    let mut power = 1.0;
    for entry in row.iter_mut().take(terms) {
        *entry = power;
        power *= u;
    }
    row
}

/// Coefficients a fit can have: order 20 (the highest allowed) refitted at L + 2 for
/// the lack-of-fit test, with room to spare.
pub(crate) const MAX_TERMS: usize = 24;

/// method §4 (paper §2.2.1, simplified): each azimuth moved by a multiple of 2π to lie
/// within π of the previous, already moved one.
#[must_use]
#[cfg(test)]
fn unwrap_azimuths(azimuths_rad: &[f64]) -> Vec<f64> {
    let mut unwrapper = AzimuthUnwrapper::default();
    azimuths_rad.iter().map(|&a| unwrapper.next(a)).collect()
}

/// [`unwrap_azimuths`] one azimuth at a time.
#[derive(Debug, Default)]
struct AzimuthUnwrapper {
    previous: Option<f64>,
}

impl AzimuthUnwrapper {
    fn next(&mut self, a: f64) -> f64 {
        let moved = match self.previous {
            None => a,
            Some(previous) => {
                let turns = ((a - previous) / TAU).round();
                let mut candidate = a - turns * TAU;
                if candidate - previous > PI {
                    candidate -= TAU;
                } else if candidate - previous < -PI {
                    candidate += TAU;
                }
                candidate
            }
        };
        self.previous = Some(moved);
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;

    #[test]
    fn the_whitener_gives_the_forward_substitution_norms() {
        // Uneven times and order 9: the worst-conditioned case the sweep fits.
        let times: Vec<f64> = (0..50)
            .map(|i| 10.0 + 0.2 * f64::from(i) + 0.01 * f64::from(i % 7))
            .collect();
        let system = NormalSystem::new(&times, 9).unwrap();
        let whitener = system.whitener();
        // Each column of G⁻¹ is forward substitution on a unit vector, to the bit.
        for column in 0..10 {
            let mut unit = [0.0; MAX_TERMS];
            unit[column] = 1.0;
            let x = system.whitened_of(&unit);
            for (row, entries) in whitener.rows().enumerate().skip(column) {
                assert_eq!(entries[column].to_bits(), x[row].to_bits(), "({row}, {column})");
            }
        }
        for t in [10.0, 10.37, 14.9, 19.98, 21.5] {
            let by_substitution: f64 = system.whitened_of(&system.basis(t)).iter().map(|x| x * x).sum();
            assert!(
                (whitener.norm2_at(t) - by_substitution).abs() <= 1e-10 * by_substitution,
                "t = {t}"
            );
            assert!((whitener.norm2_of(&system.basis(t)) - by_substitution).abs() <= 1e-10 * by_substitution);
        }
        // Σ h_i over the fitted points is the trace of the hat matrix, L + 1.
        let trace: f64 = times.iter().map(|&t| whitener.norm2_at(t)).sum();
        assert!(within(trace, 10.0, 1e-9), "trace {trace}");
    }

    #[test]
    fn norms_four_at_a_time_are_the_norms_one_at_a_time() {
        let times: Vec<f64> = (0..51)
            .map(|i| 3.0 + 0.13 * f64::from(i) + 0.01 * f64::from(i * i % 7))
            .collect();
        for order in [0, 3, 7, 12] {
            let whitener = NormalSystem::new(&times, order).unwrap().whitener();
            // 51 times: twelve lanes of four and a remainder of three.
            let each = whitener.norm2_each(&times);
            let one_by_one: Vec<u64> = times.iter().map(|&t| whitener.norm2_at(t).to_bits()).collect();
            assert_eq!(
                each.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                one_by_one,
                "order {order}"
            );
            let summed = each.iter().fold(0.0, |sum, norm| sum + norm);
            assert_eq!(
                whitener.norm2_sum(&times).to_bits(),
                summed.to_bits(),
                "order {order}"
            );
        }
    }

    #[test]
    fn exact_polynomial_is_recovered() {
        let times: Vec<f64> = (0..20).map(|i| 100.0 + 0.5 * f64::from(i)).collect();
        let truth = |t: f64| 3.0 - 2.0 * t + 0.25 * t * t;
        let values: Vec<f64> = times.iter().map(|&t| truth(t)).collect();
        let system = NormalSystem::new(&times, 3).unwrap();
        let poly = system.fit(&times, &values);
        for &t in &times {
            assert!(within(poly.value(t), truth(t), 1e-9));
            assert!(within(poly.rate(t), -2.0 + 0.5 * t, 1e-9));
        }
    }

    #[test]
    fn the_refit_from_shared_sums_is_the_refit_from_scratch() {
        let points: Vec<Sample> = (0..30)
            .map(|i| {
                let t = 10.0 + 0.37 * f64::from(i);
                Sample {
                    time_s: t,
                    range_m: 1000.0 + 3.0 * t + (t * 1.7).sin(),
                    azimuth_rad: (6.2 + 0.01 * t) % TAU,
                    elevation_rad: 0.1 + 0.001 * (t * 0.9).cos(),
                    range_rate_mps: f64::NAN,
                }
            })
            .collect();
        let scale = TimeScale::of_window(9.5, 22.0);
        let (fit, refit) = WindowFit::with_refit(&points, scale, 3).unwrap();
        let alone = WindowFit::from_points(&points, scale, 3).unwrap();
        let higher = WindowFit::from_points(&points, scale, 5).unwrap();
        let refit = refit.expect("30 points allow order 5");
        for (a, b) in [(&fit, &alone), (&refit, &higher)] {
            assert_eq!(a.range_m, b.range_m);
            assert_eq!(a.azimuth_rad, b.azimuth_rad);
            assert_eq!(a.elevation_rad, b.elevation_rad);
        }
        // Fewer than L + 4 points: no refit.
        assert!(WindowFit::with_refit(&points[..6], scale, 3).unwrap().1.is_none());
        // The three chains side by side give each polynomial's own value, bit for bit,
        // and so do four times at once.
        let times = [9.5, 10.0, 13.37, 22.0];
        let four = refit.values_at_lanes(times);
        for (t, values) in times
            .into_iter()
            .chain([25.0])
            .zip(four.into_iter().chain([refit.values_at(25.0)]))
        {
            let [r, a, e] = refit.values_at(t);
            assert_eq!(r.to_bits(), refit.range_m.value(t).to_bits());
            assert_eq!(a.to_bits(), refit.azimuth_rad.value(t).to_bits());
            assert_eq!(e.to_bits(), refit.elevation_rad.value(t).to_bits());
            assert_eq!(values.map(f64::to_bits), [r, a, e].map(f64::to_bits), "t = {t}");
        }
    }

    #[test]
    fn sums_four_points_at_a_time_are_the_sums_point_by_point() {
        // 31 points: seven groups of four and three left over.
        let points: Vec<Sample> = (0..31)
            .map(|i| {
                let t = 4.0 + 0.29 * f64::from(i);
                Sample {
                    time_s: t,
                    range_m: 5000.0 - 7.0 * t + (t * 2.3).sin(),
                    azimuth_rad: (6.25 + 0.02 * t) % TAU,
                    elevation_rad: 0.2 + 0.003 * (t * 1.1).cos(),
                    range_rate_mps: f64::NAN,
                }
            })
            .collect();
        let scale = TimeScale::of_window(3.9, 13.0);
        let terms = 9;
        let sums = WindowSums::of(&points, scale, terms);
        let mut power_sums = [0.0; 2 * MAX_TERMS - 1];
        let mut rhs = [[0.0; MAX_TERMS]; 3];
        let azimuths = unwrap_azimuths(&points.iter().map(|p| p.azimuth_rad).collect::<Vec<_>>());
        let first = [points[0].range_m, azimuths[0], points[0].elevation_rad];
        for (point, azimuth) in points.iter().zip(azimuths) {
            let u = scale.u(point.time_s);
            let mut power = 1.0;
            for k in 0..2 * terms - 1 {
                power_sums[k] += power;
                if k < terms {
                    let values = [point.range_m, azimuth, point.elevation_rad];
                    for ((sums, value), offset) in rhs.iter_mut().zip(values).zip(first) {
                        sums[k] += power * (value - offset);
                    }
                }
                power *= u;
            }
        }
        for k in 0..terms {
            for l in 0..=k {
                assert_eq!(
                    sums.normal[k][l].to_bits(),
                    power_sums[k + l].to_bits(),
                    "({k}, {l})"
                );
            }
        }
        assert_eq!(
            sums.rhs.map(|r| r.map(f64::to_bits)),
            rhs.map(|r| r.map(f64::to_bits))
        );
        assert_eq!(sums.offsets, first);
    }

    #[test]
    fn a_large_constant_in_the_values_does_not_cost_the_fit_its_precision() {
        // A target 17 km out, moving 300 m in the window: fitted as they were, the
        // values came out up to 3e-9 m from the exact least-squares fit (method §7 allows
        // 1e-9 on a residual). Fitted from the first point, the fit of the far track
        // is the fit of the same track near zero, shifted, to within an ulp or so of
        // 17 km (fitted as they were: up to 17 ulps apart).
        let track = |offset: f64| -> Vec<Sample> {
            (0..40)
                .map(|i| {
                    let t = 8300.0 + 0.1 * f64::from(i);
                    Sample {
                        time_s: t,
                        range_m: offset + 75.0 * t - 622_500.0 + 3.0 * (t * 1.7).sin(),
                        azimuth_rad: 1.0,
                        elevation_rad: 0.1,
                        range_rate_mps: f64::NAN,
                    }
                })
                .collect()
        };
        let (near, far) = (track(0.0), track(17_000.0));
        let scale = TimeScale::of_window(near[0].time_s, near[39].time_s);
        let near_fit = WindowFit::with_refit(&near, scale, 7).unwrap().0;
        let far_fit = WindowFit::with_refit(&far, scale, 7).unwrap().0;
        let ulp = 17_000f64.next_up() - 17_000.0;
        for point in &near {
            let shifted = far_fit.range_m.value(point.time_s) - 17_000.0;
            let gap = (shifted - near_fit.range_m.value(point.time_s)).abs();
            assert!(gap < 4.0 * ulp, "at {}: {gap:e}", point.time_s);
        }
    }

    #[test]
    fn hand_computed_line_fit() {
        // Points (0,0), (1,1), (2,3): least-squares line y = -1/6 + 1.5 t.
        let system = NormalSystem::new(&[0.0, 1.0, 2.0], 1).unwrap();
        let poly = system.fit(&[0.0, 1.0, 2.0], &[0.0, 1.0, 3.0]);
        assert!((poly.value(0.0) + 1.0 / 6.0).abs() < 1e-14);
        assert!(within(poly.rate(0.7), 1.5, 1e-14));
        // u = t - 1 here, so the coefficients are (4/3, 3/2).
        assert!(within(poly.coefficients[0], 4.0 / 3.0, 1e-14));
        assert!(within(poly.coefficients[1], 1.5, 1e-14));
    }

    #[test]
    fn too_few_points_fail_to_factor() {
        assert!(NormalSystem::new(&[0.0, 1.0, 2.0], 3).is_none());
        assert!(NormalSystem::new(&[5.0], 0).is_none());
    }

    #[test]
    fn unwrap_crosses_north_continuously() {
        let deg = |d: f64| d.to_radians();
        let out = unwrap_azimuths(&[deg(358.0), deg(359.5), deg(0.5), deg(2.0), deg(-1.0)]);
        let expected = [358.0, 359.5, 360.5, 362.0, 359.0];
        for (o, e) in out.iter().zip(expected) {
            assert!(within(o.to_degrees(), e, 1e-9), "{} vs {e}", o.to_degrees());
        }
    }
}
