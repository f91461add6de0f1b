//! Per-pixel-column decimation: a plot never gets more points than it can show.

/// Keeps, per pixel column of the visible x range, the points with the lowest and
/// highest y (in x order); outside the visible range only the first and last point,
/// so the data's extent stays known. Input must be sorted by x.
#[must_use]
pub(crate) fn decimate(points: &[[f64; 2]], x_min: f64, x_max: f64, columns: usize) -> Vec<[f64; 2]> {
    let columns = columns.max(1);
    if points.len() <= 2 * columns || !(x_max > x_min) {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * columns + 2);
    if let Some(first) = points.first().filter(|p| p[0] < x_min) {
        out.push(*first);
    }
    let width = (x_max - x_min) / columns as f64;
    let start = points.partition_point(|p| p[0] < x_min);
    let end = points.partition_point(|p| p[0] <= x_max);
    let mut i = start;
    while i < end {
        let column = ((points[i][0] - x_min) / width).floor();
        let mut j = i;
        let (mut low, mut high) = (i, i);
        while j < end && ((points[j][0] - x_min) / width).floor() == column {
            if points[j][1] < points[low][1] {
                low = j;
            }
            if points[j][1] > points[high][1] {
                high = j;
            }
            j += 1;
        }
        let (a, b) = if low <= high { (low, high) } else { (high, low) };
        out.push(points[a]);
        if b != a {
            out.push(points[b]);
        }
        i = j;
    }
    if let Some(last) = points.last().filter(|p| p[0] > x_max) {
        out.push(*last);
    }
    out
}

/// The last decimation of one point set, kept while the view's span and width stay
/// the same: a still plot of millions of points then costs nothing per frame.
#[derive(Debug, Default)]
pub(crate) struct Decimated {
    key: Option<(u64, u64, usize)>,
    points: Vec<[f64; 2]>,
}

impl Decimated {
    /// [`decimate`] of `points` (the same set on every call), reused when unchanged.
    pub fn of(&mut self, points: &[[f64; 2]], x_min: f64, x_max: f64, columns: usize) -> &[[f64; 2]] {
        let key = (x_min.to_bits(), x_max.to_bits(), columns);
        if self.key != Some(key) {
            self.points = decimate(points, x_min, x_max, columns);
            self.key = Some(key);
        }
        &self.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_million_points_become_two_per_column_and_keep_the_extremes() {
        let points: Vec<[f64; 2]> = (0..1_000_000)
            .map(|i| {
                let x = f64::from(i) * 1e-3;
                [x, (x * 7.0).sin() + if i == 500_000 { 10.0 } else { 0.0 }]
            })
            .collect();
        let out = decimate(&points, 0.0, 1000.0, 800);
        assert!(out.len() <= 2 * 800 + 2, "{}", out.len());
        assert!(out.iter().any(|p| p[1] > 9.0), "the spike survives");
        assert!(out.windows(2).all(|w| w[0][0] <= w[1][0]), "still sorted");
    }

    #[test]
    fn a_kept_decimation_is_redone_only_when_the_view_changes() {
        let points: Vec<[f64; 2]> = (0..10_000).map(|i| [f64::from(i), f64::from(i % 13)]).collect();
        let mut kept = Decimated::default();
        let first = kept.of(&points, 0.0, 10_000.0, 100).to_vec();
        assert_eq!(first, decimate(&points, 0.0, 10_000.0, 100));
        // Another set with the same view is not looked at: the key is the view.
        assert_eq!(kept.of(&[], 0.0, 10_000.0, 100), &first[..]);
        assert_eq!(
            kept.of(&points, 0.0, 5_000.0, 100),
            &decimate(&points, 0.0, 5_000.0, 100)[..]
        );
    }

    #[test]
    fn zoomed_in_keeps_the_visible_detail_and_the_extent() {
        let points: Vec<[f64; 2]> = (0..10_000).map(|i| [f64::from(i), f64::from(i % 7)]).collect();
        let out = decimate(&points, 100.0, 150.0, 1000);
        assert_eq!(out.first(), points.first());
        assert_eq!(out.last(), points.last());
        assert_eq!(out.len(), 51 + 2, "all 51 visible points, plus the two ends");
    }
}
