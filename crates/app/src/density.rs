//! Drawing where a million points lie. Past a few points per pixel column a scatter
//! plot shows only its extremes: keeping each column's lowest and highest point drew
//! a range residual centred on zero as two bands at ±12 m with nothing between. Here
//! each pixel counts the points that fall in it and is shaded by that count, so the
//! eye sees the bulk where it is, and the axis spans the central 99.8 % of the values
//! with the rest drawn at its edge as marked outliers (the span is
//! `stats::plot_range`).

use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use egui_plot::{MarkerShape, PlotImage, PlotPoint, PlotUi, Points};

/// Points per pixel column above which the density is drawn instead of the points.
pub(crate) const POINTS_PER_COLUMN: usize = 4;

/// Counts of `points` per cell of a `columns` x `rows` grid over `x` by `y`, row 0 at
/// the top (the highest y). Points outside the grid are not counted.
#[must_use]
pub(crate) fn count_grid(
    points: &[[f64; 2]],
    x: (f64, f64),
    y: (f64, f64),
    columns: usize,
    rows: usize,
) -> Vec<u32> {
    let mut counts = vec![0u32; columns * rows];
    if columns == 0 || rows == 0 || !(x.1 > x.0) || !(y.1 > y.0) {
        return counts;
    }
    let (cw, rh) = ((x.1 - x.0) / columns as f64, (y.1 - y.0) / rows as f64);
    for &[px, py] in points {
        if !(px >= x.0 && px <= x.1 && py >= y.0 && py <= y.1) {
            continue;
        }
        let column = (((px - x.0) / cw) as usize).min(columns - 1);
        let row = rows - 1 - (((py - y.0) / rh) as usize).min(rows - 1);
        counts[row * columns + column] += 1;
    }
    counts
}

/// The grid as an image in `colour`: an empty cell is transparent, one point is
/// faint, and opacity grows with the logarithm of the count, so that single outliers
/// and a bulk of thousands both stay visible.
#[must_use]
pub(crate) fn shade(counts: &[u32], columns: usize, colour: Color32) -> ColorImage {
    let rows = counts.len().checked_div(columns).unwrap_or(0);
    let max = counts.iter().copied().max().unwrap_or(0).max(1);
    let scale = (1.0 + f64::from(max)).ln();
    let pixels = counts
        .iter()
        .map(|&c| {
            if c == 0 {
                Color32::TRANSPARENT
            } else {
                let level = 0.25 + 0.75 * (1.0 + f64::from(c)).ln() / scale;
                Color32::from_rgba_unmultiplied(colour.r(), colour.g(), colour.b(), (level * 255.0) as u8)
            }
        })
        .collect();
    ColorImage::new([columns, rows], pixels)
}

/// One plot's density image, redrawn only when the view or its size changes.
#[derive(Default)]
pub(crate) struct DensityView {
    key: Option<[u64; 6]>,
    texture: Option<TextureHandle>,
}

impl DensityView {
    /// Draws the density of `points` (sorted by x) where they lie in the plot's view,
    /// within `extent` (their time span by the axis range). The image covers the data,
    /// not the whole view: an item as large as the view would make auto-bounds grow it.
    pub fn draw(
        &mut self,
        plot_ui: &mut PlotUi<'_>,
        name: &str,
        points: &[[f64; 2]],
        extent: [(f64, f64); 2],
        colour: Color32,
    ) {
        let bounds = plot_ui.plot_bounds();
        let view = [
            (bounds.min()[0], bounds.max()[0]),
            (bounds.min()[1], bounds.max()[1]),
        ];
        let clip = |(a, b): (f64, f64), (v0, v1): (f64, f64)| (a.max(v0), b.min(v1));
        let (x, y) = (clip(extent[0], view[0]), clip(extent[1], view[1]));
        let size = plot_ui.response().rect.size();
        if !(x.1 > x.0 && y.1 > y.0 && view[0].1 > view[0].0 && view[1].1 > view[1].0) {
            return;
        }
        let share = |(a, b): (f64, f64), (v0, v1): (f64, f64)| (b - a) / (v1 - v0);
        let columns = (f64::from(size.x) * share(x, view[0])).clamp(1.0, 4096.0) as usize;
        let rows = (f64::from(size.y) * share(y, view[1])).clamp(1.0, 4096.0) as usize;
        let key = [
            x.0.to_bits(),
            x.1.to_bits(),
            y.0.to_bits(),
            y.1.to_bits(),
            columns as u64,
            rows as u64,
        ];
        if self.key != Some(key) || self.texture.is_none() {
            let start = points.partition_point(|p| p[0] < x.0);
            let end = points.partition_point(|p| p[0] <= x.1);
            let counts = count_grid(&points[start..end], x, y, columns, rows);
            let image = shade(&counts, columns, colour);
            match &mut self.texture {
                Some(texture) => texture.set(image, TextureOptions::NEAREST),
                None => {
                    self.texture = Some(plot_ui.ctx().load_texture(name, image, TextureOptions::NEAREST));
                }
            }
            self.key = Some(key);
        }
        if let Some(texture) = &self.texture {
            let centre = PlotPoint::new(0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
            let span = egui::vec2((x.1 - x.0) as f32, (y.1 - y.0) as f32);
            plot_ui.image(PlotImage::new(name, texture.id(), centre, span));
        }
    }
}

/// Whether `points` (sorted by x) have more points in the x span than the density
/// threshold for `columns` pixel columns.
#[must_use]
pub(crate) fn too_many(points: &[[f64; 2]], x: (f64, f64), columns: usize) -> bool {
    let start = points.partition_point(|p| p[0] < x.0);
    let end = points.partition_point(|p| p[0] <= x.1);
    end - start > POINTS_PER_COLUMN * columns.max(1)
}

/// Points beyond the axis span, drawn on its edge as triangles pointing the way
/// they lie, with their count in the legend.
pub(crate) fn edge_outliers(
    plot_ui: &mut PlotUi<'_>,
    outliers: &[[f64; 2]],
    (lo, hi): (f64, f64),
    colour: Color32,
) {
    if outliers.is_empty() {
        return;
    }
    let (above, below): (Vec<[f64; 2]>, Vec<[f64; 2]>) = outliers.iter().partition(|p| p[1] > hi);
    let name = format!("beyond the axis ({})", outliers.len());
    for (points, edge, shape) in [(above, hi, MarkerShape::Up), (below, lo, MarkerShape::Down)] {
        if points.is_empty() {
            continue;
        }
        let at_edge: Vec<[f64; 2]> = points.iter().map(|p| [p[0], edge]).collect();
        plot_ui.points(
            Points::new(name.clone(), at_edge)
                .shape(shape)
                .filled(true)
                .radius(4.0)
                .color(colour),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_inside_is_counted_once_in_its_cell() {
        let points = [
            [0.0, 0.0],
            [0.99, 0.99],
            [1.0, 1.0],
            [0.5, 0.2],
            [2.0, 0.5],
            [0.5, -1.0],
        ];
        let counts = count_grid(&points, (0.0, 1.0), (0.0, 1.0), 2, 2);
        // Row 0 is the top half: (0.99, 0.99) and (1, 1) in its right cell.
        assert_eq!(counts, vec![0, 2, 1, 1]);
        assert_eq!(counts.iter().sum::<u32>(), 4, "the two outside are left out");
    }

    #[test]
    fn a_denser_cell_is_more_opaque_and_an_empty_one_clear() {
        let image = shade(&[0, 1, 10, 1000], 2, Color32::from_rgb(10, 20, 30));
        let alpha: Vec<u8> = image.pixels.iter().map(egui::Color32::a).collect();
        assert_eq!(alpha[0], 0);
        assert!(
            alpha[1] > 0 && alpha[1] < alpha[2] && alpha[2] < alpha[3],
            "{alpha:?}"
        );
        assert_eq!(alpha[3], 255);
    }
}
