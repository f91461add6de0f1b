//! Every colour Boresight draws with, for the workbench and the report alike: one
//! colour-blind-safe palette (Okabe & Ito, "Color Universal Design", 2008). Verdicts,
//! data and estimates each get their own hue, so points, the bias line and its interval
//! stay apart. Colours are plain sRGB triples so that neither the GUI toolkit nor the
//! plotting library is needed to name them.

pub type Rgb = [u8; 3];

pub const BLACK: Rgb = [0, 0, 0];
pub const BLUE: Rgb = [0, 114, 178];
pub const VERMILLION: Rgb = [213, 94, 0];
pub const BLUISH_GREEN: Rgb = [0, 158, 115];
pub const ORANGE: Rgb = [230, 159, 0];
pub const SKY_BLUE: Rgb = [86, 180, 233];
pub const REDDISH_PURPLE: Rgb = [204, 121, 167];
pub const YELLOW: Rgb = [240, 228, 66];
pub const GREY: Rgb = [150, 150, 150];

/// "Biased", a failed check or an error.
pub const BIASED: Rgb = VERMILLION;
pub const UNBIASED: Rgb = BLUISH_GREEN;
/// "Undetermined", and warnings.
pub const UNDETERMINED: Rgb = ORANGE;

/// Measurements and residuals.
pub const DATA: Rgb = SKY_BLUE;
/// An estimate drawn over the data: a bias line, a fitted density, a model line.
pub const ESTIMATE: Rgb = REDDISH_PURPLE;
/// Each window's own bias and interval in the residual plots.
pub const WINDOW_BIAS: Rgb = BLUISH_GREEN;
/// A theoretical curve or zero line the data is compared with.
pub const THEORY: Rgb = GREY;

/// One colour per sensor, in the trial's name order.
pub const SENSORS: [Rgb; 7] = [
    BLUE,
    ORANGE,
    BLUISH_GREEN,
    REDDISH_PURPLE,
    SKY_BLUE,
    VERMILLION,
    YELLOW,
];

/// On a light page (the report, exported plots) the workbench's white fit line and
/// yellow interval would vanish: these take their place.
pub mod on_light {
    use super::Rgb;
    /// The reference fit over the tracks.
    pub const FIT: Rgb = super::BLACK;
    /// A bias's 95 % interval, dashed.
    pub const INTERVAL: Rgb = super::BLUE;
    /// The tolerance band ±δ, dashed.
    pub const TOLERANCE: Rgb = super::VERMILLION;
}

/// `rgb` as CSS `#rrggbb`.
#[must_use]
#[cfg(feature = "report")]
pub(crate) fn css(rgb: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2])
}
