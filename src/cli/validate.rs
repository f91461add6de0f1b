//! `boresight validate`: the validation study with a progress bar and its figures.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use clap::Args;

use super::args::{FitArgs, validate_scenarios};
use super::exit::{CliError, EXIT_ANALYSIS_ERROR};

use boresight_core::Settings;
use boresight_core::robust::ReferenceRule;
use boresight_sim::simulate::Scenario;
use boresight_sim::validate::{ModeRates, Rate, ScenarioFigures, validate};
use boresight_sim::validate_outliers::outlier_study;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A scenario to study; repeat for several (default: all).
    #[arg(long = "scenario", value_parser = validate_scenarios())]
    pub scenarios: Vec<Scenario>,
    /// Trials without bias, and as many with the scenario's biases.
    #[arg(long, default_value_t = 200)]
    pub seeds: usize,
    #[command(flatten)]
    pub fit: FitArgs,
    /// The outlier study instead: `ship-outliers` trials (gross errors planted in every
    /// sensor) with robust statistics, under the one-at-a-time reference rule and the
    /// first, all-at-once one.
    #[arg(long)]
    pub outliers: bool,
    /// The reference of the outlier study (default: the sensor with the most measurements).
    #[arg(long)]
    pub reference: Option<String>,
}

/// The line under each study's title.
const PERCENTAGES: &str = "Figures are percentages ± one binomial standard error.";

pub fn run_validate(args: &ValidateArgs) -> Result<(), CliError> {
    if args.outliers {
        return run_outlier_study(args);
    }
    let scenarios = if args.scenarios.is_empty() {
        Scenario::ALL.to_vec()
    } else {
        args.scenarios.clone()
    };
    let settings = Settings {
        order: args.fit.order,
        window_len: args.fit.window,
        ..Settings::default()
    };
    super::print(&format!(
        "Validation study: {} trials without bias and {} with the scenario's biases per scenario, order {}, W = {}.\n{PERCENTAGES}\n",
        args.seeds, args.seeds, args.fit.order, args.fit.window
    ))?;
    for scenario in scenarios {
        let progress = AtomicUsize::new(0);
        let total = 2 * args.seeds;
        let outcome = std::thread::scope(|scope| {
            let worker = scope.spawn(|| validate(scenario, args.seeds, &settings, &progress));
            while !worker.is_finished() {
                show_progress(scenario.name(), progress.load(Ordering::Relaxed), total);
                std::thread::sleep(Duration::from_millis(200));
            }
            worker.join()
        });
        show_progress(scenario.name(), total, total);
        eprintln!();
        match outcome {
            Ok(Ok(figures)) => super::print(&describe(&figures))?,
            Ok(Err(e)) => return Err(failed(&e.to_string())),
            Err(_) => return Err(failed("a worker thread panicked")),
        }
    }
    Ok(())
}

/// The outlier study under both reference rules, one table.
fn run_outlier_study(args: &ValidateArgs) -> Result<(), CliError> {
    let settings = Settings {
        reference: args.reference.clone(),
        order: args.fit.order,
        window_len: args.fit.window,
        ..Settings::default()
    };
    super::print(&format!(
        "Outlier study: {} ship-outliers trials ({} gross errors of 30 to 60 sigma planted in each sensor at random, {} more in the reference on window end points at W = {}), robust statistics, order {}, W = {}.\n{PERCENTAGES}\n",
        args.seeds,
        boresight_sim::simulate_outliers::GROSS_ERRORS_PER_SENSOR,
        boresight_sim::simulate_outliers::END_POINT_ERRORS,
        Settings::default().window_len,
        args.fit.order,
        args.fit.window
    ))?;
    let mut table = String::new();
    for (label, rule) in [
        ("studentized, one at a time", ReferenceRule::Studentized),
        ("raw, one at a time (2nd)", ReferenceRule::RawOneAtATime),
        ("raw, all at once (1st)", ReferenceRule::AllAtOnce),
    ] {
        let progress = AtomicUsize::new(0);
        let outcome = std::thread::scope(|scope| {
            let worker = scope.spawn(|| outlier_study(args.seeds, &settings, rule, &progress));
            while !worker.is_finished() {
                show_progress("outliers", progress.load(Ordering::Relaxed), args.seeds);
                std::thread::sleep(Duration::from_millis(200));
            }
            worker.join()
        });
        show_progress("outliers", args.seeds, args.seeds);
        eprintln!();
        let figures = match outcome {
            Ok(Ok(figures)) => figures,
            Ok(Err(e)) => return Err(failed(&e.to_string())),
            Err(_) => return Err(failed("a worker thread panicked")),
        };
        if table.is_empty() {
            let _ = writeln!(table, "\nreference `{}`", figures.reference);
            let _ = writeln!(
                table,
                "  {:<27} {:>17} {:>17} {:>17} {:>21} {:>8} {:>17} {:>17} {:>17}",
                "reference rule",
                "planted excluded",
                "in the reference",
                "on window ends",
                "clean excluded",
                "dropped",
                "trials exact",
                "paper covers",
                "calibrated covers"
            );
        }
        let _ = writeln!(
            table,
            "  {label:<27} {:>17} {:>17} {:>17} {:>21} {:>8} {:>17} {:>17} {:>17}",
            percent(figures.recall),
            percent(figures.reference_recall),
            percent(figures.end_point_recall),
            format!(
                "{} of {}",
                figures.false_exclusions.hits, figures.false_exclusions.cases
            ),
            figures.dropped_windows,
            percent(figures.exact),
            percent(figures.coverage.paper),
            percent(figures.coverage.calibrated),
        );
    }
    super::print(&table)
}

fn failed(why: &str) -> CliError {
    CliError {
        status: EXIT_ANALYSIS_ERROR,
        message: format!("boresight: validation failed: {why}"),
    }
}

fn show_progress(name: &str, done: usize, total: usize) {
    const WIDTH: usize = 30;
    let filled = (done * WIDTH).checked_div(total).unwrap_or(WIDTH);
    let bar = format!("{}{}", "#".repeat(filled), ".".repeat(WIDTH - filled));
    // On a terminal the bar redraws in place; in a log, one line per call would flood it.
    if std::io::stderr().is_terminal() {
        eprint!("\r{name:<11} [{bar}] {done}/{total} trials");
    } else if done == total {
        eprint!("{name:<11} [{bar}] {done}/{total} trials");
    }
}

fn percent(rate: Rate) -> String {
    if rate.cases == 0 {
        return "-".into();
    }
    format!(
        "{:6.2} ± {:.2} %",
        100.0 * rate.fraction(),
        100.0 * rate.std_error()
    )
}

fn line(label: &str, rates: ModeRates) -> String {
    format!(
        "  {label:<44} {:>17} {:>17}\n",
        percent(rates.paper),
        percent(rates.calibrated)
    )
}

/// The printed figures of one scenario.
#[must_use]
pub fn describe(figures: &ScenarioFigures) -> String {
    let mut out = format!(
        "\n{} ({} + {} trials)\n  {:<44} {:>17} {:>17}\n",
        figures.scenario.name(),
        figures.seeds,
        figures.seeds,
        "",
        "paper (§6)",
        "calibrated (§9)"
    );
    out += &line(
        "false \"biased\", per no-bias trial",
        figures.false_biased_per_trial,
    );
    out += &line("false \"biased\", per test", figures.false_biased_per_test);
    out += &line("reference fit reported not valid (no bias)", figures.fit_invalid);
    out += "  95 % interval covers the set bias:\n";
    for p in &figures.parameters {
        if p.never_measured() {
            let _ = writeln!(out, "    {} {}: not measured", p.sensor, p.parameter.name());
        } else {
            out += &line(&format!("  {} {}", p.sensor, p.parameter.name()), p.coverage);
        }
    }
    out += "  false \"biased\" (no bias), per parameter:\n";
    for p in figures.parameters.iter().filter(|p| !p.never_measured()) {
        out += &line(&format!("  {} {}", p.sensor, p.parameter.name()), p.false_biased);
    }
    out += "  power (\"biased\" when a bias is set):\n";
    for p in &figures.parameters {
        if let Some(power) = p.power {
            let label = format!(
                "  {} {} (bias {} {})",
                p.sensor,
                p.parameter.name(),
                p.set_bias,
                p.parameter.unit()
            );
            out += &line(&label, power);
        }
    }
    let _ = write!(
        out,
        "  error model (with the reference fit's error in its uncertainty):\n  {:<44} {:>17}\n  {:<44} {:>17}\n",
        "false \"biased\" per no-bias trial, any term",
        percent(figures.error_model_false_per_trial),
        "  ... time bias, range gain or range-rate term",
        percent(figures.extended_false_per_trial)
    );
    let _ = writeln!(
        out,
        "  {:<44} {:>17} {:>17}\n  {:<44} {:>17} {:>17}",
        "plausibility warning per trial (any check):",
        "no bias",
        "biases set",
        "",
        percent(figures.implausible_per_trial.0),
        percent(figures.implausible_per_trial.1)
    );
    let _ = writeln!(
        out,
        "  {:<36} {:>9} {:>17} {:>17} {:>17}  recovered (biased trials)",
        "term", "estimated", "covers set value", "false \"biased\"", "power"
    );
    for t in figures.terms.iter().filter(|t| t.estimated.hits > 0) {
        let recovered = t.recovered.map_or(String::new(), |(mean, se)| {
            format!("{mean:.5} ± {se:.5} (set {} {})", t.set, t.term.unit())
        });
        let _ = writeln!(
            out,
            "    {:<34} {:>8.0}% {:>17} {:>17} {:>17}  {recovered}",
            format!("{} {}", t.sensor, t.term.name()),
            100.0 * t.estimated.fraction(),
            percent(t.coverage),
            percent(t.false_biased),
            t.power.map_or("-".to_owned(), percent),
        );
    }
    out
}
