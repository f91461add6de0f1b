//! `boresight convert`: ASTERIX CAT048 recordings to one tracks CSV (method §13).

use std::path::PathBuf;

use clap::Args;

use super::exit::{CliError, EXIT_ANALYSIS_ERROR};
use super::{export, refuse_overwrites, session};

use boresight_io::asterix::AsterixClock;
use boresight_io::asterix::convert::write_converted;
use boresight_io::output::input_guard::InputGuard;

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// ASTERIX recordings (raw blocks or pcap captures), in time order.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The UTC date (YYYY-MM-DD) of the first record's time of day (default for a pcap
    /// capture: the date its packet time stamps give).
    #[arg(long, value_parser = boresight_core::clock::parse_date_days)]
    pub date: Option<i64>,
    /// The tracks CSV to write (`time_utc,sensor,target,range_m,azimuth_deg`).
    #[arg(long)]
    pub out: PathBuf,
    /// Renames as for `analyze --rename`.
    #[arg(long)]
    pub rename: Option<PathBuf>,
}

/// method §13: ASTERIX files to one tracks CSV, rows in file order, duplicates removed.
pub(crate) fn run_convert(args: &ConvertArgs) -> Result<(), CliError> {
    let mut guard = InputGuard::of(&args.files);
    if let Some(rename) = &args.rename {
        guard.add(rename);
    }
    refuse_overwrites(&guard, &[args.out.as_path()])?;
    let renames = session::read_renames(args.rename.as_deref())?;
    let mut clock = AsterixClock::new(args.date);
    let mut rows = Vec::new();
    let mut reports = Vec::new();
    for path in &args.files {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            CliError::load(&boresight_core::error::LoadError::file(
                &name,
                format!("cannot read file: {e}"),
            ))
        })?;
        if boresight_io::asterix::recognise_named(&name, &bytes).is_none() {
            return Err(CliError::load(&boresight_core::error::LoadError::AtByte {
                file: name,
                offset: 0,
                message: boresight_io::asterix::why_not_asterix(&bytes),
            }));
        }
        let (file_rows, counts) = clock.read(&name, &bytes).map_err(|e| CliError::load(&e))?;
        if let (Some(dated), Some(captured)) = (counts.dated_days, counts.capture_date_days)
            && dated != captured
        {
            let note = boresight_core::trial::LoadNote::AsterixDateDisagrees {
                file: name.clone(),
                dated,
                captured,
            };
            eprintln!("warning: {note}");
        }
        rows.extend(file_rows);
        reports.push(counts);
    }
    // An empty table would be a file that looks converted and holds nothing: say what
    // each recording held instead, and write nothing.
    if rows.is_empty() {
        let held: Vec<String> = reports.iter().map(ToString::to_string).collect();
        return Err(CliError {
            status: EXIT_ANALYSIS_ERROR,
            message: format!(
                "boresight: no CAT048 plot to convert, nothing written: {}",
                held.join("; ")
            ),
        });
    }
    if let Some(renames) = &renames {
        for row in &mut rows {
            renames.rename(&mut row.sensor, &mut row.target);
        }
    }
    export(&args.out, |out| write_converted(&rows, out))?;
    for counts in &reports {
        eprintln!("{counts}");
    }
    eprintln!("boresight: wrote {} rows to {}", rows.len(), args.out.display());
    Ok(())
}
