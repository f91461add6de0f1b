//! What a simulation gives: its files, and the truth behind them (every bias, noise
//! and motion the simulator set), for checking estimates against. Shared by the
//! simulators of every scenario.

use std::path::Path;

use serde::Serialize;

use boresight_core::error::LoadError;
use boresight_core::trial::Trial;
use boresight_io::load::TrialLoader;
use boresight_io::load::profile::ImportProfile;
use boresight_io::load::rename::Renames;
use boresight_io::output::write_atomically;

/// The rename file `--asterix` writes beside the recording.
pub const ASTERIX_RENAME_FILE: &str = "surv-rename.txt";

/// The set noise and bias of one sensor, as written to `truth.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SensorTruth {
    pub name: String,
    pub kind: String,
    pub rate_hz: f64,
    /// Noise σ: range m, azimuth deg, elevation deg.
    pub noise: [f64; 3],
    /// Bias: range m, azimuth deg, elevation deg.
    pub bias: [f64; 3],
    /// Body-frame mounting position (x starboard, y up, z bow), m.
    pub mount_m: Option<[f64; 3]>,
    /// method §10.5 τ: a measurement stamped t is taken at t − τ, s.
    pub time_bias_s: f64,
    /// method §10.5 ζ: the range is stretched by ζ·10⁻⁶, ppm.
    pub range_gain_ppm: f64,
    /// Range-rate noise σ, m/s; `None`: the sensor reports no range rate.
    pub range_rate_noise_mps: Option<f64>,
    pub range_rate_bias_mps: f64,
}

impl SensorTruth {
    /// No error beyond noise and offsets; the fields every scenario sets are filled in.
    pub(crate) fn plain() -> Self {
        SensorTruth {
            name: String::new(),
            kind: String::new(),
            rate_hz: 1.0,
            noise: [0.0; 3],
            bias: [0.0; 3],
            mount_m: None,
            time_bias_s: 0.0,
            range_gain_ppm: 0.0,
            range_rate_noise_mps: None,
            range_rate_bias_mps: 0.0,
        }
    }
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TargetTruth {
    pub id: String,
    pub description: String,
    pub start_s: f64,
    pub end_s: f64,
}

/// Everything the simulator set, for checking estimates against.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Truth {
    pub scenario: String,
    pub seed: u64,
    /// Measurements given a gross error (ship-outliers).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gross_errors: Vec<crate::simulate_outliers::GrossError>,
    pub sensors: Vec<SensorTruth>,
    pub targets: Vec<TargetTruth>,
    pub ship_motion: Option<String>,
}

/// The simulated files (name, CSV text) and the truth behind them.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub files: Vec<(String, String)>,
    /// Binary files (method §13 ASTERIX), with `--asterix`.
    pub binary_files: Vec<(String, Vec<u8>)>,
    /// The UTC date (days since 1970) the binary files' times of day need.
    pub date_days: Option<i64>,
    pub truth: Truth,
}

/// What to change in a scenario, for validation studies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// `false`: every sensor unbiased (the null hypothesis of the verdicts).
    pub biases: bool,
    /// ship-partial: the 2-D radar as an ASTERIX CAT048 recording (with a rename file
    /// for its names), every other file on the clock from [`ASTERIX_EPOCH_S`](crate::simulate::ASTERIX_EPOCH_S).
    pub asterix: bool,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            biases: true,
            asterix: false,
        }
    }
}

impl Simulation {
    /// Loads the simulated files as a trial, exactly as if read from disk.
    ///
    /// # Errors
    /// Never for the built-in scenarios; a `LoadError` would mean a simulator bug.
    pub fn load(&self) -> Result<Trial, LoadError> {
        let mut loader = TrialLoader::default();
        // Import profiles first: they apply to the files read after them.
        let is_profile = |name: &str| {
            Path::new(name)
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        };
        for (name, text) in self.files.iter().filter(|(n, _)| is_profile(n)) {
            loader.use_profiles(vec![ImportProfile::from_text(name, text)?]);
        }
        loader.set_date(self.date_days);
        for (name, text) in self.files.iter().filter(|(n, _)| !is_profile(n)) {
            if name == ASTERIX_RENAME_FILE {
                loader.use_renames(Renames::from_bytes(name, text.as_bytes())?);
                continue;
            }
            let stem = name.trim_end_matches(".csv");
            loader.add_bytes(name, stem, text.as_bytes())?;
        }
        for (name, bytes) in &self.binary_files {
            loader.add_bytes(name, name, bytes)?;
        }
        loader.finish()
    }

    /// Writes the CSV files and `truth.json` into `dir` (created if needed).
    ///
    /// # Errors
    /// The folder cannot be created or a file cannot be written.
    pub fn write_to(&self, dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut written = Vec::new();
        let texts = self.files.iter().map(|(n, t)| (n, t.as_bytes()));
        for (name, bytes) in texts.chain(self.binary_files.iter().map(|(n, b)| (n, b.as_slice()))) {
            let path = dir.join(name);
            write_atomically(&path, |out| out.write_all(bytes))?;
            written.push(path);
        }
        let truth = serde_json::to_string_pretty(&self.truth).map_err(std::io::Error::other)?;
        let path = dir.join("truth.json");
        write_atomically(&path, |out| out.write_all(truth.as_bytes()))?;
        written.push(path);
        Ok(written)
    }
}
