//! Every colour the workbench uses, in one colour-blind-safe palette (Okabe & Ito,
//! "Color Universal Design", 2008). Verdicts, data and estimates each get their own
//! hue, so points, the bias line and its interval stay apart on screen.

use egui::Color32;

use crate::analysis::stats::Verdict;

pub const BLUE: Color32 = Color32::from_rgb(0, 114, 178);
pub const VERMILLION: Color32 = Color32::from_rgb(213, 94, 0);
pub const BLUISH_GREEN: Color32 = Color32::from_rgb(0, 158, 115);
pub const ORANGE: Color32 = Color32::from_rgb(230, 159, 0);
pub const SKY_BLUE: Color32 = Color32::from_rgb(86, 180, 233);
pub const REDDISH_PURPLE: Color32 = Color32::from_rgb(204, 121, 167);
pub const YELLOW: Color32 = Color32::from_rgb(240, 228, 66);
pub const GREY: Color32 = Color32::from_rgb(150, 150, 150);

/// A verdict, a failed check or an error.
pub const BIASED: Color32 = VERMILLION;
pub const UNBIASED: Color32 = BLUISH_GREEN;
/// "Undetermined", and warnings.
pub const UNDETERMINED: Color32 = ORANGE;
pub const WARNING: Color32 = ORANGE;
pub const ERROR: Color32 = VERMILLION;

/// Measurements and residuals.
pub const DATA: Color32 = SKY_BLUE;
/// An estimate drawn over the data: a bias line, a fitted density, a model line.
pub const ESTIMATE: Color32 = REDDISH_PURPLE;
/// Points left out by robust statistics, drawn as crosses: a red no sensor has.
pub const EXCLUDED: Color32 = Color32::from_rgb(255, 40, 40);
/// Each window's own bias and interval in the residual view.
pub const WINDOW_BIAS: Color32 = BLUISH_GREEN;
/// Values beyond a plot's axis, drawn on its edge.
pub const OUTLIER: Color32 = GREY;
/// A theoretical curve or zero line the data is compared with.
pub const THEORY: Color32 = GREY;
/// The reference fit drawn over the tracks.
pub const FIT: Color32 = Color32::WHITE;
/// The window the user selected and a window being picked: magenta, a hue no
/// sensor, verdict or estimate has.
pub const SELECTED: Color32 = Color32::from_rgb(255, 64, 255);
/// The shading of the reference fit's windows on their track.
pub const WINDOW: Color32 = Color32::from_rgb(170, 190, 230);

/// The 95 % interval of an estimate, dashed: a hue apart from the estimate's, so the
/// bias line and its bounds are not taken for one another.
#[must_use]
pub fn interval() -> Color32 {
    YELLOW
}

/// One colour per sensor, in the trial's name order.
pub const SENSORS: [Color32; 7] = [
    BLUE,
    ORANGE,
    BLUISH_GREEN,
    REDDISH_PURPLE,
    SKY_BLUE,
    VERMILLION,
    YELLOW,
];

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
