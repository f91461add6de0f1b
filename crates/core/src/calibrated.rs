//! method §9: the calibrated mode. The reference fit's error is propagated into each
//! sensor's bias through the window's Cholesky factor; the reference fit is checked
//! by Anderson–Darling on studentized residuals (`stats/anderson_darling.rs`), with a
//! lack-of-fit warning.

use rayon::prelude::*;

use crate::fit::MAX_TERMS;
use crate::fit::{TimeScale, WindowFit};
use crate::quantity::Parameter;
use crate::residuals::SensorResiduals;
use crate::stats::anderson_darling::{AndersonDarling, anderson_darling};
use crate::stats::compensated_sum::NeumaierSum;
use crate::stats::distributions::{chi2_sf, t_quantile, t_two_sided_p};
use crate::stats::{Moments, Verdict};

pub use crate::stats::anderson_darling::{AD_CRIT_01, AD_CRIT_05};

/// se_windows this many times SE_cal suggests correlated errors (a filtered track, a
/// time bias): the residuals are not independent, so intervals built on them are too
/// narrow.
pub const CORRELATED_RATIO: f64 = 1.5;
/// `lof_pass` when the lack-of-fit p-value is at least this.
const LOF_LEVEL: f64 = 0.01;

/// How much of one residual set's mean comes from the window's fit error (method §9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitLoading {
    /// n_w: the set's measurements in the window.
    pub n: usize,
    /// q_w = ‖G⁻¹a_w‖², a_w the mean of φ(v_k).
    pub q: f64,
    /// T_w = Σ_k ‖G⁻¹φ(v_k)‖².
    pub t_sum: f64,
}

/// What one window contributes to the calibrated statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowCalibration {
    /// m_w, the reference's points, and ν_w = m_w − L − 1.
    pub reference_points: usize,
    pub dof: usize,
    /// RSS_w,p of the reference's residuals (m, deg²), per parameter.
    pub rss: [f64; 3],
    /// RSS⁺_w,p after refitting at order L + 2; `None` when m_w < L + 4 (or the refit
    /// does not factor).
    pub rss_plus: Option<[f64; 3]>,
    /// h_i of the reference's residuals, in their order.
    pub leverages: Vec<f64>,
    /// One per residual set of the window, in the same order (the reference first),
    /// per parameter: a partial sensor's sets differ by parameter (method §12).
    pub loadings: Vec<[FitLoading; 3]>,
}

impl WindowCalibration {
    /// `residuals` are the window's sets, reference first; `refit_rss` are the
    /// reference's squared residuals summed per parameter against the same window
    /// fitted at order L + 2.
    #[must_use]
    pub fn new(fit: &WindowFit, residuals: &[SensorResiduals], refit_rss: Option<[f64; 3]>) -> Self {
        let system = &fit.system;
        let reference_points = residuals.first().map_or(0, SensorResiduals::len);
        let dof = reference_points.saturating_sub(system.order + 1);
        let rss_of =
            |set: &SensorResiduals| Parameter::ALL.map(|p| set.values(p).iter().map(|v| v * v).sum());
        let rss = residuals.first().map_or([0.0; 3], rss_of);
        let rss_plus = refit_rss.filter(|_| reference_points >= system.order + 4);
        let whitener = system.whitener();
        let leverages = residuals
            .first()
            .map(|r| whitener.norm2_each(&r.time_s))
            .unwrap_or_default();
        // `norms` are the sets' ‖G⁻¹φ‖² when already at hand (the reference's leverages).
        let loading_of = |times: &[f64], norms: Option<&[f64]>| {
            let n = times.len();
            let t_sum = norms.map_or_else(
                || whitener.norm2_sum(times),
                |norms| norms.iter().fold(0.0, |sum, norm| sum + norm),
            );
            let mut mean_basis = power_sums(system.scale, times, system.order + 1);
            for m in &mut mean_basis {
                *m /= n as f64;
            }
            FitLoading {
                n,
                q: whitener.norm2_of(&mean_basis),
                t_sum,
            }
        };
        let loadings = residuals
            .iter()
            .enumerate()
            .map(|(i, set)| {
                let all = set.len();
                let counts = Parameter::ALL.map(|p| set.count(p));
                if counts.iter().all(|&n| n == all) {
                    let norms = (i == 0).then_some(leverages.as_slice());
                    [loading_of(&set.time_s, norms); 3]
                } else {
                    Parameter::ALL.map(|p| loading_of(&set.times(p), None))
                }
            })
            .collect();
        WindowCalibration {
            reference_points,
            dof,
            rss,
            rss_plus,
            leverages,
            loadings,
        }
    }

    /// σ²_w,p = RSS_w,p / ν_w.
    fn variance(&self, p: Parameter) -> f64 {
        self.rss[p as usize] / self.dof as f64
    }
}

/// Σ_k u_k^j for j < `terms` over the scaled `times`, the sums taken time after time;
/// four times' powers are built side by side, as their chains are serial.
fn power_sums(scale: TimeScale, times: &[f64], terms: usize) -> [f64; MAX_TERMS] {
    fn add<const N: usize>(sums: &mut [f64], scale: TimeScale, times: &[f64]) {
        let u: [f64; N] = std::array::from_fn(|s| scale.u(times[s]));
        let mut power = [1.0; N];
        for sum in sums {
            for s in 0..N {
                *sum += power[s];
                power[s] *= u[s];
            }
        }
    }
    let mut sums = [0.0; MAX_TERMS];
    let mut groups = times.chunks_exact(4);
    for group in &mut groups {
        add::<4>(&mut sums[..terms], scale, group);
    }
    for t in groups.remainder() {
        add::<1>(&mut sums[..terms], scale, std::slice::from_ref(t));
    }
    sums
}

/// One window as the calibrated statistics see it: its calibration and residual sets.
#[derive(Debug, Clone, Copy)]
pub struct CalibrationInput<'a> {
    pub calibration: &'a WindowCalibration,
    pub residuals: &'a [SensorResiduals],
}

/// The propagated-error test of a sensor's bias (method §9), present when N ≥ 2 and
/// V_own + V_fit > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibratedTest {
    pub se_own: f64,
    pub se_fit: f64,
    pub std_error: f64,
    pub ci95_low: f64,
    pub ci95_high: f64,
    pub t: f64,
    /// ν_cal (Welch–Satterthwaite, real).
    pub dof: f64,
    pub crit_01: f64,
    pub crit_001: f64,
    pub p_value: f64,
}

/// The lack-of-fit check against order L + 2 (method §9): a warning, not validity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LackOfFit {
    /// 2K⁺.
    pub dof: usize,
    /// X and its p-value; `None` when K⁺ = 0.
    pub statistic: Option<(f64, f64)>,
}

impl LackOfFit {
    #[must_use]
    pub fn p_value(&self) -> Option<f64> {
        self.statistic.map(|(_, p)| p)
    }

    /// Passes when p ≥ 0.01; `None` when no window allows the refit.
    #[must_use]
    pub fn pass(&self) -> Option<bool> {
        self.p_value().map(|p| p >= LOF_LEVEL)
    }
}

/// One row of the calibrated table.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibratedParam {
    pub is_reference: bool,
    pub n: usize,
    pub windows: usize,
    pub bias: Option<f64>,
    pub precision_cal: Option<f64>,
    /// Sensor rows only.
    pub test: Option<CalibratedTest>,
    pub verdict: Verdict,
    /// Model-free window-clustered standard error and its dof K_s − 1 (sensor rows).
    pub se_windows: Option<(f64, usize)>,
    /// Reference rows: `None` when not applicable (n < 8 or s_r = 0).
    pub anderson_darling: Option<AndersonDarling>,
    /// Reference rows only.
    pub lack_of_fit: Option<LackOfFit>,
}

/// A sensor's calibrated statistics for range, azimuth and elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibratedSensor {
    pub sensor: String,
    pub params: [CalibratedParam; 3],
}

impl CalibratedParam {
    /// Whether the window-clustered standard error says the errors are correlated.
    #[must_use]
    pub fn looks_correlated(&self) -> bool {
        matches!((self.se_windows, self.test), (Some((windows_se, _)), Some(test)) if windows_se > CORRELATED_RATIO * test.std_error)
    }
}

impl CalibratedSensor {
    #[must_use]
    pub fn param(&self, parameter: Parameter) -> &CalibratedParam {
        &self.params[parameter as usize]
    }

    /// The parameters with residuals (method §12: the others have no row).
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| self.param(p).n > 0)
            .collect()
    }
}

/// The calibrated statistics of every named sensor over `windows` (reference first in
/// `sensors`); sensors no window covers are left out.
#[must_use]
pub fn calibrated_stats(windows: &[CalibrationInput<'_>], sensors: &[&str]) -> Vec<CalibratedSensor> {
    calibrated_stats_with(windows, sensors, &[])
}

/// A sensor's n, mean and standard deviation of each parameter's residuals over the
/// windows, when already computed (`pooled::pooled_moments`).
pub(crate) type KnownMoments<'a> = (&'a str, [Option<Moments>; 3]);

/// [`calibrated_stats`], taking the moments of the sensors in `known` from there
/// rather than from another pass over their residuals.
#[must_use]
pub(crate) fn calibrated_stats_with(
    windows: &[CalibrationInput<'_>],
    sensors: &[&str],
    known: &[KnownMoments<'_>],
) -> Vec<CalibratedSensor> {
    let known_of = |sensor: &str, p: Parameter| {
        known
            .iter()
            .find(|(name, _)| *name == sensor)
            .map_or(Given::No, |(_, moments)| Given::Moments(moments[p as usize]))
    };
    let Some((&reference, others)) = sensors.split_first() else {
        return Vec::new();
    };
    let reference_covered = windows
        .iter()
        .any(|w| w.residuals.first().is_some_and(|r| r.sensor == reference));
    let mut rows: Vec<(&str, Vec<Covered<'_>>)> = Vec::with_capacity(sensors.len());
    if reference_covered {
        rows.push((reference, Vec::new()));
    }
    for &sensor in others {
        let covered: Vec<Covered<'_>> = windows
            .iter()
            .filter_map(|w| {
                let index = w.residuals.iter().position(|r| r.sensor == sensor)?;
                Some((
                    w.calibration,
                    &w.residuals[index],
                    w.calibration.loadings.get(index)?,
                ))
            })
            .collect();
        if !covered.is_empty() {
            rows.push((sensor, covered));
        }
    }
    // One task per (sensor, parameter), as for the paper's statistics: the reference's
    // Anderson–Darling sorts the most values.
    let params: Vec<CalibratedParam> = (0..rows.len() * 3)
        .into_par_iter()
        .map(|task| {
            let (i, p) = (task / 3, Parameter::ALL[task % 3]);
            let known = known_of(rows[i].0, p);
            if reference_covered && i == 0 {
                reference_param(windows, p, known)
            } else {
                sensor_param(&rows[i].1, p, known)
            }
        })
        .collect();
    rows.iter()
        .zip(params.chunks_exact(3))
        .map(|((sensor, _), chunk)| CalibratedSensor {
            sensor: (*sensor).to_owned(),
            params: [chunk[0].clone(), chunk[1].clone(), chunk[2].clone()],
        })
        .collect()
}

/// A sensor's moments of one parameter's values as the caller has them: computed
/// already (`None` inside when under two values), or not.
#[derive(Debug, Clone, Copy)]
enum Given {
    Moments(Option<Moments>),
    No,
}

impl Given {
    fn or_compute(self, compute: impl FnOnce() -> Option<Moments>) -> Option<Moments> {
        match self {
            Given::Moments(moments) => moments,
            Given::No => compute(),
        }
    }
}

/// A window covering a sensor: its calibration, the sensor's residuals and loadings.
type Covered<'a> = (&'a WindowCalibration, &'a SensorResiduals, &'a [FitLoading; 3]);

/// What a sensor's calibrated row is computed from (method §9), for one parameter.
struct SensorEstimate {
    n: usize,
    windows: usize,
    /// `None` when n < 2 (or the values have no moments).
    sums: Option<EstimateSums>,
}

struct EstimateSums {
    bias: f64,
    s2: f64,
    v_own: f64,
    v_fit: f64,
    dof_denominator: f64,
    fit_noise: f64,
    clustered: f64,
}

impl EstimateSums {
    /// V_own + V_fit, the bias's variance.
    fn variance(&self) -> f64 {
        self.v_own + self.v_fit
    }

    /// ν_cal (Welch–Satterthwaite) of [`Self::variance`].
    fn dof(&self) -> f64 {
        self.variance() * self.variance() / self.dof_denominator
    }
}

/// `known`: the moments of the sensor's values of `p`, if already computed.
fn sensor_estimate(all_covered: &[Covered<'_>], p: Parameter, known: Given) -> SensorEstimate {
    // method §12: only the windows where the sensor measured p, with that n_w.
    let covered: Vec<(&WindowCalibration, &SensorResiduals, &FitLoading)> = all_covered
        .iter()
        .map(|(c, r, l)| (*c, *r, &l[p as usize]))
        .filter(|(_, _, l)| l.n > 0)
        .collect();
    let n: usize = covered.iter().map(|(_, _, l)| l.n).sum();
    let windows = covered.len();
    let mut estimate = SensorEstimate {
        n,
        windows,
        sums: None,
    };
    if n < 2 {
        return estimate;
    }
    // Read in place: the same sums in the same order as over a copy of the values.
    let moments = known.or_compute(|| {
        Moments::of(
            covered
                .iter()
                .flat_map(|(_, r, _)| r.column(p).iter().copied().filter(|v| !v.is_nan())),
        )
    });
    let Some(Moments { mean: bias, sd, .. }) = moments else {
        return estimate;
    };
    let big_n = n as f64;
    let s2 = sd * sd;
    let v_own = s2 / big_n;
    let mut v_fit = 0.0;
    let mut dof_denominator = v_own * v_own / (big_n - 1.0);
    let mut fit_noise = 0.0;
    let mut clustered = 0.0;
    for &(calibration, residuals, loading) in &covered {
        let nw = loading.n as f64;
        let sigma2 = calibration.variance(p);
        let c = nw * nw * loading.q * sigma2 / (big_n * big_n);
        v_fit += c;
        dof_denominator += c * c / calibration.dof as f64;
        fit_noise += sigma2 * (loading.t_sum - nw * nw * loading.q / big_n);
        // The measured values summed in place: the sum `values(p)` would give.
        let window_mean = residuals
            .column(p)
            .iter()
            .filter(|v| !v.is_nan())
            .fold(-0.0, |sum, v| sum + v)
            / nw;
        clustered += nw * nw * (window_mean - bias).powi(2) / (big_n * big_n);
    }
    estimate.sums = Some(EstimateSums {
        bias,
        s2,
        v_own,
        v_fit,
        dof_denominator,
        fit_noise,
        clustered,
    });
    estimate
}

fn sensor_param(all_covered: &[Covered<'_>], p: Parameter, known: Given) -> CalibratedParam {
    let SensorEstimate { n, windows, sums } = sensor_estimate(all_covered, p, known);
    let mut row = CalibratedParam {
        is_reference: false,
        n,
        windows,
        bias: None,
        precision_cal: None,
        test: None,
        verdict: Verdict::Undetermined,
        se_windows: None,
        anderson_darling: None,
        lack_of_fit: None,
    };
    let Some(sums) = sums else {
        return row;
    };
    let (bias, big_n) = (sums.bias, n as f64);
    row.bias = Some(bias);
    row.precision_cal = Some((sums.s2 - sums.fit_noise / (big_n - 1.0)).max(0.0).sqrt());
    if windows >= 2 {
        let k = windows as f64;
        row.se_windows = Some((((k / (k - 1.0)) * sums.clustered).sqrt(), windows - 1));
    }
    let variance = sums.variance();
    if variance > 0.0 {
        let dof = sums.dof();
        let std_error = variance.sqrt();
        let t = bias / std_error;
        let half_width = t_quantile(0.975, dof) * std_error;
        let crit_01 = t_quantile(1.0 - 0.005, dof);
        let crit_001 = t_quantile(1.0 - 0.0005, dof);
        row.verdict = Verdict::from_t(t, crit_01, crit_001);
        row.test = Some(CalibratedTest {
            se_own: sums.v_own.sqrt(),
            se_fit: sums.v_fit.sqrt(),
            std_error,
            ci95_low: bias - half_width,
            ci95_high: bias + half_width,
            t,
            dof,
            crit_01,
            crit_001,
            p_value: t_two_sided_p(t, dof),
        });
    }
    row
}

/// A sensor's calibrated bias and its 95 % interval per parameter within one window
/// (method §9 on that window alone): the numbers [`calibrated_stats`] gives the window's
/// row, without the tests and the reference's Anderson–Darling that a plot of window
/// biases does not show (they were nearly all of its time). `None` when the window
/// does not cover `sensor`; the reference's own entries are `None` (it has no test).
#[must_use]
pub(crate) fn window_interval(
    input: CalibrationInput<'_>,
    sensor: &str,
) -> Option<[Option<(f64, f64, f64)>; 3]> {
    let index = input.residuals.iter().position(|r| r.sensor == sensor)?;
    if index == 0 {
        return Some([None; 3]);
    }
    let covered = [(
        input.calibration,
        &input.residuals[index],
        input.calibration.loadings.get(index)?,
    )];
    Some(Parameter::ALL.map(|p| {
        let sums = sensor_estimate(&covered, p, Given::No).sums?;
        let variance = sums.variance();
        if !(variance > 0.0) {
            return None;
        }
        let half_width = t_quantile(0.975, sums.dof()) * variance.sqrt();
        Some((sums.bias, sums.bias - half_width, sums.bias + half_width))
    }))
}

fn reference_param(windows: &[CalibrationInput<'_>], p: Parameter, known: Given) -> CalibratedParam {
    let n: usize = windows.iter().map(|w| w.calibration.reference_points).sum();
    // The reference is complete (method §12), so its columns are its values; read in
    // place, as the studentised copy is the one the test needs.
    let values = windows
        .iter()
        .filter_map(|w| w.residuals.first())
        .flat_map(|r| r.column(p).iter().copied());
    let rss: f64 = windows.iter().map(|w| w.calibration.rss[p as usize]).sum();
    let dof: usize = windows.iter().map(|w| w.calibration.dof).sum();
    // Window by window into one buffer of their number (collecting the flattened
    // windows stepped through them one value at a time).
    let mut studentized = Vec::with_capacity(n);
    for w in windows {
        if let Some(r) = w.residuals.first() {
            studentized.extend(
                r.column(p)
                    .iter()
                    .zip(&w.calibration.leverages)
                    .map(|(xi, h)| xi / (1.0 - h).sqrt()),
            );
        }
    }
    CalibratedParam {
        is_reference: true,
        n,
        windows: windows.len(),
        bias: known
            .or_compute(|| Moments::of(values.clone()))
            .map(|m| m.mean)
            .or_else(|| values.clone().next()),
        precision_cal: (dof > 0).then(|| (rss / dof as f64).sqrt()),
        test: None,
        verdict: Verdict::Reference,
        se_windows: None,
        anderson_darling: anderson_darling(studentized),
        lack_of_fit: Some(lack_of_fit(windows, p)),
    }
}

/// method §9: X = Σ (m_w − L − 3)·ln(RSS/RSS⁺) over windows with m_w ≥ L + 4 and RSS > 0.
fn lack_of_fit(windows: &[CalibrationInput<'_>], p: Parameter) -> LackOfFit {
    let mut statistic = NeumaierSum::default();
    let mut count = 0;
    for w in windows {
        let c = w.calibration;
        let (rss, Some(rss_plus)) = (c.rss[p as usize], c.rss_plus) else {
            continue;
        };
        if !(rss > 0.0) {
            continue;
        }
        // m_w − L − 3 = ν_w − 2.
        statistic.add((c.dof as f64 - 2.0) * (rss / rss_plus[p as usize]).ln());
        count += 1;
    }
    let dof = 2 * count;
    LackOfFit {
        dof,
        statistic: (count > 0).then(|| {
            let x = statistic.total();
            (x, chi2_sf(x, dof as f64))
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::NormalSystem;
    use crate::residuals::SensorResiduals;
    use crate::test_support::close;

    fn times() -> Vec<f64> {
        vec![0.0, 1.0, 2.5, 3.0, 4.2, 5.0, 6.0, 7.5, 8.0, 10.0]
    }

    #[test]
    fn leverages_and_fit_loadings_match_the_hat_matrix() {
        let system = NormalSystem::new(&times(), 2).unwrap();
        // numpy: H = A (AᵀA)⁻¹ Aᵀ with A = vander((t − 5)/5, 3, increasing=True); diag(H)[:3]
        for (t, h) in times().into_iter().zip([
            0.609_152_468_455_475_1,
            0.293_377_066_904_100_2,
            0.168_522_489_982_498_6,
        ]) {
            assert!(close(system.whitener().norm2_at(t), h, 1e-12));
        }
        // The leverages of the fitted points sum to L + 1 (trace of the hat matrix).
        let trace: f64 = times().into_iter().map(|t| system.whitener().norm2_at(t)).sum();
        assert!(close(trace, 3.0, 1e-12));
        // A sensor at 1.5 s and 9.0 s: q = āᵀ(AᵀA)⁻¹ā, T = tr(P (AᵀA)⁻¹ Pᵀ) (numpy).
        let fit = crate::fit::WindowFit {
            range_m: system.fit(&times(), &[0.0; 10]),
            azimuth_rad: system.fit(&times(), &[0.0; 10]),
            elevation_rad: system.fit(&times(), &[0.0; 10]),
            system,
        };
        let set = |sensor: &str, time_s: Vec<f64>| SensorResiduals {
            sensor: sensor.into(),
            range_m: vec![1.0; time_s.len()],
            azimuth_deg: vec![1.0; time_s.len()],
            elevation_deg: vec![1.0; time_s.len()],
            range_rate_mps: Vec::new(),
            time_s,
        };
        let calibration =
            WindowCalibration::new(&fit, &[set("ref", times()), set("b", vec![1.5, 9.0])], None);
        let loading = calibration.loadings[1][0];
        assert_eq!(
            calibration.loadings[1], [loading; 3],
            "a complete set loads alike"
        );
        assert_eq!(loading.n, 2);
        assert!(close(loading.q, 0.132_837_177_339_509_56, 1e-12));
        assert!(close(loading.t_sum, 0.587_167_897_877_202_9, 1e-12));
        assert_eq!((calibration.reference_points, calibration.dof), (10, 7));
        assert_eq!(calibration.rss, [10.0; 3]);
        assert_eq!(
            calibration.rss_plus, None,
            "m_w < L + 4 would have no refit; none was given"
        );
    }

    /// A window whose calibration is set by hand, for the pooling formulas.
    fn window(
        rss: f64,
        dof: usize,
        sets: Vec<(SensorResiduals, FitLoading)>,
    ) -> (WindowCalibration, Vec<SensorResiduals>) {
        let (residuals, loadings): (Vec<_>, Vec<_>) = sets.into_iter().map(|(r, l)| (r, [l; 3])).unzip();
        (
            WindowCalibration {
                reference_points: residuals[0].len(),
                dof,
                rss: [rss; 3],
                rss_plus: None,
                leverages: vec![0.3; residuals[0].len()],
                loadings,
            },
            residuals,
        )
    }

    fn inputs_of<'a>(windows: &[&'a (WindowCalibration, Vec<SensorResiduals>)]) -> Vec<CalibrationInput<'a>> {
        windows
            .iter()
            .map(|w| CalibrationInput {
                calibration: &w.0,
                residuals: &w.1,
            })
            .collect()
    }

    fn residual_set(sensor: &str, values: &[f64]) -> SensorResiduals {
        SensorResiduals {
            sensor: sensor.into(),
            time_s: (0..values.len()).map(|i| i as f64).collect(),
            range_m: values.to_vec(),
            azimuth_deg: values.to_vec(),
            elevation_deg: values.to_vec(),
            range_rate_mps: Vec::new(),
        }
    }

    #[test]
    fn sensor_bias_propagates_the_fit_error_with_satterthwaite_dof() {
        let reference = residual_set("ref", &[0.1, -0.2, 0.05, 0.05, 0.0, 0.1, -0.1]);
        let loading = |n, q, t_sum| FitLoading { n, q, t_sum };
        let w1 = window(
            0.4,
            5,
            vec![
                (reference.clone(), loading(7, 0.0, 0.0)),
                (residual_set("b", &[1.0, 2.0, 1.5]), loading(3, 0.2, 0.9)),
            ],
        );
        let w2 = window(
            0.9,
            3,
            vec![
                (reference, loading(7, 0.0, 0.0)),
                (residual_set("b", &[3.0, 2.5]), loading(2, 0.3, 0.8)),
            ],
        );
        let inputs = inputs_of(&[&w1, &w2]);
        let table = calibrated_stats(&inputs, &["ref", "b"]);
        let b = table[1].param(Parameter::Range);
        // By hand from method §9: values 1, 2, 1.5, 3, 2.5: mean 2, s² = 0.625, N = 5.
        let (s2, n): (f64, f64) = (0.625, 5.0);
        let c1: f64 = 9.0 * 0.2 * (0.4 / 5.0) / 25.0;
        let c2: f64 = 4.0 * 0.3 * (0.9 / 3.0) / 25.0;
        let v_own = s2 / n;
        let v = v_own + c1 + c2;
        let dof = v * v / (v_own * v_own / 4.0 + c1 * c1 / 5.0 + c2 * c2 / 3.0);
        let test = b.test.unwrap();
        assert!(close(b.bias.unwrap(), 2.0, 1e-15));
        assert!(close(test.std_error, v.sqrt(), 1e-14));
        assert!(close(test.se_fit, (c1 + c2).sqrt(), 1e-14));
        assert!(close(test.dof, dof, 1e-13));
        assert!(close(test.t, 2.0 / v.sqrt(), 1e-14));
        let fit_noise = 0.4 / 5.0 * (0.9 - 9.0 * 0.2 / n) + 0.9 / 3.0 * (0.8 - 4.0 * 0.3 / n);
        assert!(close(
            b.precision_cal.unwrap(),
            (s2 - fit_noise / 4.0f64).sqrt(),
            1e-14
        ));
        // Window means 1.5 and 2.75 around 2: K/(K−1)·Σ n_w²(ξ̄_w − ξ̄)²/N².
        let clustered = 2.0 * (9.0 * 0.25 + 4.0 * 0.5625) / 25.0;
        assert_eq!(b.se_windows.map(|(_, dof)| dof), Some(1));
        assert!(close(b.se_windows.unwrap().0, f64::sqrt(clustered), 1e-14));
        assert_eq!((b.n, b.windows), (5, 2));
        // The reference row: pooled RSS over pooled dof, A² n/a below 8... here 14 points.
        let r = table[0].param(Parameter::Range);
        assert!(close(r.precision_cal.unwrap(), (1.3f64 / 8.0).sqrt(), 1e-14));
        assert_eq!(r.verdict, Verdict::Reference);
        assert_eq!(
            r.lack_of_fit,
            Some(LackOfFit {
                dof: 0,
                statistic: None
            }),
            "no window has a refit"
        );
    }

    #[test]
    fn edge_rules_leave_fields_empty() {
        let reference = residual_set("ref", &[0.1, -0.1, 0.0]);
        let loading = |n| FitLoading {
            n,
            q: 0.0,
            t_sum: 0.0,
        };
        // One measurement: N < 2, only n and windows.
        let lone = window(
            0.0,
            1,
            vec![
                (reference.clone(), loading(3)),
                (residual_set("b", &[4.0]), loading(1)),
            ],
        );
        let inputs = inputs_of(&[&lone]);
        let b = calibrated_stats(&inputs, &["ref", "b"])[1]
            .param(Parameter::Range)
            .clone();
        assert_eq!(
            (b.n, b.windows, b.bias, b.test, b.se_windows),
            (1, 1, None, None, None)
        );
        assert_eq!(b.verdict, Verdict::Undetermined);
        // Constant residuals and an exact reference fit: V_own + V_fit = 0.
        let flat = window(
            0.0,
            1,
            vec![
                (reference, loading(3)),
                (residual_set("b", &[4.0, 4.0]), loading(2)),
            ],
        );
        let inputs = inputs_of(&[&flat]);
        let table = calibrated_stats(&inputs, &["ref", "b"]);
        let b = table[1].param(Parameter::Range);
        assert_eq!(
            (b.bias, b.test, b.verdict),
            (Some(4.0), None, Verdict::Undetermined)
        );
        assert_eq!(b.se_windows, None, "one window: K_s < 2");
        // Three reference points: Anderson–Darling does not apply.
        assert_eq!(table[0].param(Parameter::Range).anderson_darling, None);
    }

    #[test]
    fn lack_of_fit_sums_log_rss_ratios_over_windows_long_enough() {
        let reference = residual_set("ref", &[0.1; 12]);
        let mut w1 = window(
            2.0,
            8,
            vec![(
                reference.clone(),
                FitLoading {
                    n: 12,
                    q: 0.0,
                    t_sum: 0.0,
                },
            )],
        );
        w1.0.rss_plus = Some([1.5; 3]);
        let mut w2 = window(
            3.0,
            8,
            vec![(
                reference,
                FitLoading {
                    n: 12,
                    q: 0.0,
                    t_sum: 0.0,
                },
            )],
        );
        w2.0.rss_plus = Some([2.5; 3]);
        let inputs = inputs_of(&[&w1, &w2]);
        let lof = lack_of_fit(&inputs, Parameter::Azimuth);
        // (m_w − L − 3) = ν_w − 2 = 6 in both windows.
        let x = 6.0 * (2.0f64 / 1.5).ln() + 6.0 * (3.0f64 / 2.5).ln();
        let (statistic, p) = lof.statistic.unwrap();
        assert_eq!(lof.dof, 4);
        assert!(close(statistic, x, 1e-14));
        assert!(close(p, chi2_sf(x, 4.0), 1e-15));
        assert_eq!(lof.pass(), Some(p >= 0.01));
    }
}
