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

/// The sensors' colours; [`SensorColours`] gives each sensor its own.
pub const SENSORS: [Rgb; 7] = [
    BLUE,
    ORANGE,
    BLUISH_GREEN,
    REDDISH_PURPLE,
    SKY_BLUE,
    VERMILLION,
    YELLOW,
];

/// One colour per sensor, the same on screen, in the report and in exported plots, and
/// kept by its name from trial to trial: each name has a preferred slot of [`SENSORS`]
/// (from a hash of the name), and a name whose slot another sensor of the trial took
/// first (in name order) takes the next free one. Made once per plot from the trial's
/// sensor names: looking a name's slot up per drawn track is then a short scan.
#[derive(Debug, Clone)]
pub struct SensorColours<'a>(Vec<(&'a str, usize)>);

impl<'a> SensorColours<'a> {
    /// The colours of these sensor names (all of a trial's, in name order).
    #[must_use]
    pub fn for_names(names: impl IntoIterator<Item = &'a str>) -> Self {
        let slots = SENSORS.len();
        let mut taken = [false; SENSORS.len()];
        let assigned = names
            .into_iter()
            .map(|name| {
                let preferred = name_slot(name);
                let slot = (0..slots)
                    .map(|k| (preferred + k) % slots)
                    .find(|&s| !taken[s])
                    .unwrap_or(preferred);
                taken[slot] = true;
                (name, slot)
            })
            .collect();
        SensorColours(assigned)
    }

    /// `sensor`'s colour; a name not of the trial gets its preferred one.
    #[must_use]
    pub fn of(&self, sensor: &str) -> Rgb {
        let slot = self
            .0
            .iter()
            .find(|(s, _)| *s == sensor)
            .map_or_else(|| name_slot(sensor), |(_, slot)| *slot);
        SENSORS[slot]
    }
}

/// A name's preferred slot: FNV-1a of its bytes (the same on every run and machine).
fn name_slot(name: &str) -> usize {
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    (hash % SENSORS.len() as u64) as usize
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensor_keeps_its_colour_in_another_trial_and_no_two_share_one() {
        let one = SensorColours::for_names(["eo", "fcr", "srch", "surv"]);
        let other = SensorColours::for_names(["fcr", "nav", "srch"]);
        let colours: Vec<Rgb> = ["eo", "fcr", "srch", "surv"].iter().map(|s| one.of(s)).collect();
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[i + 1..].iter().all(|b| b != a), "{colours:?}");
        }
        // Kept by name unless another name of the trial took the slot first.
        for name in ["fcr", "srch"] {
            let preferred = SENSORS[name_slot(name)];
            assert!(
                one.of(name) == preferred && other.of(name) == preferred,
                "{name} moved: {:?} then {:?}",
                one.of(name),
                other.of(name)
            );
        }
    }

    #[test]
    fn a_name_whose_slot_is_taken_takes_the_next_free_one() {
        let names = ["a", "b", "c", "d", "e", "f", "g"];
        let colours = SensorColours::for_names(names);
        let mut all: Vec<Rgb> = names.iter().map(|n| colours.of(n)).collect();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), SENSORS.len(), "seven names, seven colours");
    }
}
