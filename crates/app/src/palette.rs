//! Every colour the workbench uses: the project's one palette (the report draws with
//! the same, see `analysis::palette`) as egui colours, plus the screen-only roles.

use egui::Color32;

use boresight_core::stats::Verdict;
use boresight_io::palette as shared;

const fn rgb(c: shared::Rgb) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

pub const BLUE: Color32 = rgb(shared::BLUE);
pub const VERMILLION: Color32 = rgb(shared::VERMILLION);
pub const BLUISH_GREEN: Color32 = rgb(shared::BLUISH_GREEN);
pub const ORANGE: Color32 = rgb(shared::ORANGE);
pub const SKY_BLUE: Color32 = rgb(shared::SKY_BLUE);
pub const REDDISH_PURPLE: Color32 = rgb(shared::REDDISH_PURPLE);
pub const YELLOW: Color32 = rgb(shared::YELLOW);
pub const GREY: Color32 = rgb(shared::GREY);

/// A verdict, a failed check or an error.
pub const BIASED: Color32 = rgb(shared::BIASED);
pub const UNBIASED: Color32 = rgb(shared::UNBIASED);
/// "Undetermined", and warnings.
pub const UNDETERMINED: Color32 = rgb(shared::UNDETERMINED);
pub(crate) const WARNING: Color32 = ORANGE;
pub(crate) const ERROR: Color32 = VERMILLION;

/// Measurements and residuals.
pub const DATA: Color32 = rgb(shared::DATA);
/// An estimate drawn over the data: a bias line, a fitted density, a model line.
pub const ESTIMATE: Color32 = rgb(shared::ESTIMATE);
/// Points left out by robust statistics, drawn as crosses: a red no sensor has.
pub(crate) const EXCLUDED: Color32 = Color32::from_rgb(255, 40, 40);
/// Each window's own bias and interval in the residual view.
pub const WINDOW_BIAS: Color32 = rgb(shared::WINDOW_BIAS);
/// Values beyond a plot's axis, drawn on its edge.
pub(crate) const OUTLIER: Color32 = GREY;
/// A theoretical curve or zero line the data is compared with.
pub const THEORY: Color32 = rgb(shared::THEORY);
/// The reference fit drawn over the tracks.
pub const FIT: Color32 = Color32::WHITE;
/// The window the user selected and a window being picked: magenta, a hue no
/// sensor, verdict or estimate has.
pub(crate) const SELECTED: Color32 = Color32::from_rgb(255, 64, 255);
/// The shading of the reference fit's windows on their track.
pub(crate) const WINDOW: Color32 = Color32::from_rgb(170, 190, 230);

/// The 95 % interval of an estimate, dashed: a hue apart from the estimate's, so the
/// bias line and its bounds are not taken for one another.
#[must_use]
pub fn interval() -> Color32 {
    YELLOW
}

/// One colour per sensor, in the trial's name order.
pub const SENSORS: [Color32; 7] = {
    let mut out = [Color32::BLACK; 7];
    let mut i = 0;
    while i < out.len() {
        out[i] = rgb(shared::SENSORS[i]);
        i += 1;
    }
    out
};

/// The colour a verdict is shown in; none for the reference row.
#[must_use]
pub fn verdict(verdict: Verdict) -> Option<Color32> {
    match verdict {
        Verdict::Biased => Some(BIASED),
        Verdict::Unbiased => Some(UNBIASED),
        Verdict::Undetermined => Some(UNDETERMINED),
        Verdict::Reference => None,
    }
}
