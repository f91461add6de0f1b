//! `boresight simulate`: a simulated trial (method §8), or a large one for benchmarks,
//! written into a folder.

use std::path::PathBuf;

use clap::Args;

use super::args::{self, parse_scenario};
use super::exit::{CliError, EXIT_LOAD_ERROR, EXIT_USAGE};

use boresight_sim::simulate::{
    ASTERIX_EPOCH_S, ASTERIX_RENAME_FILE, Scenario, SimulationOptions, simulate_with,
};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario (`large`: a big trial for benchmarks, with --rows).
    #[arg(value_parser = args::simulate_scenario_names())]
    pub scenario: String,
    /// Measurements to write for `large`.
    #[arg(long, default_value_t = 1_000_000)]
    pub rows: u64,
    /// Output folder (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// ship-partial: write the 2-D radar as an ASTERIX CAT048 recording (`surv.ast`)
    /// with a rename file for its names; the other files get clock times.
    #[arg(long)]
    pub asterix: bool,
}

pub(crate) fn run_simulate(args: &SimulateArgs) -> Result<(), CliError> {
    let (written, what) = if args.scenario == "large" {
        let written = boresight_sim::simulate_large::write_large_trial(&args.out, args.rows, args.seed);
        (written, format!("large ({} rows)", args.rows))
    } else {
        let scenario = parse_scenario(&args.scenario).map_err(|e| CliError {
            status: EXIT_LOAD_ERROR,
            message: format!("boresight: {e}, or large"),
        })?;
        if args.asterix && scenario != Scenario::ShipPartial {
            return Err(CliError {
                status: EXIT_USAGE,
                message: "boresight: --asterix goes with the ship-partial scenario only".into(),
            });
        }
        let options = SimulationOptions {
            asterix: args.asterix,
            ..SimulationOptions::default()
        };
        (
            simulate_with(scenario, args.seed, options).write_to(&args.out),
            scenario.name().to_owned(),
        )
    };
    let paths = written.map_err(|e| CliError::write(&format!("into {}", args.out.display()), &e))?;
    eprintln!(
        "boresight: wrote {} files of scenario {what} (seed {}) to {}",
        paths.len(),
        args.seed,
        args.out.display()
    );
    if args.asterix {
        let dir = args.out.display();
        eprintln!(
            "boresight: analyse it with: boresight analyze {dir}/*.csv {dir}/surv.ast --date {} --rename {dir}/{ASTERIX_RENAME_FILE}",
            boresight_core::clock::epoch_text(ASTERIX_EPOCH_S)
                .get(..10)
                .unwrap_or("")
        );
    }
    if args.scenario == Scenario::GeoTrial.name() {
        let dir = args.out.display();
        eprintln!(
            "boresight: analyse it with: boresight analyze {dir}/*.csv {dir}/nav.nmea --profile {dir}/srch-profile.json"
        );
    }
    Ok(())
}
