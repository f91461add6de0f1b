//! Exports written off the UI thread: a trial report runs the order sweep, draws its
//! plots and hashes every input (seconds at a million rows), and a residuals table of
//! a million rows takes longer than a frame to format. The window keeps drawing, and
//! the status bar says what the export is doing.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::Instant;

use crate::job::Job;
use crate::live_trial::Source;
use boresight_core::error_model::SensorErrorModel;
use boresight_core::load_context::LoadContext;
use boresight_core::quantity::{Parameter, RowKind};
use boresight_core::settings::Method;
use boresight_core::sweep::Sweep;
use boresight_core::{CorrectedTrial, Report};
use boresight_io::report::plots::{PlotKind, sensor_plots_svg};
use boresight_io::tables::kind::TableKind;
use boresight_io::tables::{TableTag, export_file::write_table_export};

/// Everything a trial report is made from, shared with the workbench.
pub struct ReportWork {
    pub sources: Vec<Source>,
    pub corrected: Arc<CorrectedTrial>,
    pub report: Arc<Report>,
    /// The order sweep when the workbench has it for these settings; else the job runs it.
    pub sweep: Option<Arc<Sweep>>,
    pub error_models: Option<Arc<Vec<SensorErrorModel>>>,
    pub first: Method,
    pub context: LoadContext,
    /// Tolerances the report judges each sensor against.
    pub limits: Option<Arc<boresight_core::acceptance::Limits>>,
}

/// What one export writes.
pub enum Work {
    Report(Box<ReportWork>),
    /// One sensor's plots as SVG, with the tolerance band of its limits.
    Svg {
        report: Arc<Report>,
        trial: String,
        sensor: String,
        kind: PlotKind,
        limits: Option<Arc<boresight_core::acceptance::Limits>>,
    },
    Table {
        report: Arc<Report>,
        kind: TableKind,
        tag: TableTag,
    },
}

/// The steps of an export, for the status bar.
const STAGES: [&str; 4] = [
    "running the order sweep",
    "hashing the inputs",
    "drawing the report",
    "writing",
];
const SWEEPING: u8 = 0;
const HASHING: u8 = 1;
const DRAWING: u8 = 2;
const WRITING: u8 = 3;

/// One export under way.
pub struct ExportJob {
    path: PathBuf,
    stage: Arc<AtomicU8>,
    started: Instant,
    job: Job<PathBuf, Result<PathBuf, String>>,
}

impl ExportJob {
    /// Starts writing `work` to `path` on a thread that repaints `waker` when done.
    #[must_use]
    pub fn start(path: PathBuf, work: Work, waker: Option<&egui::Context>) -> Self {
        let stage = Arc::new(AtomicU8::new(WRITING));
        let job_stage = Arc::clone(&stage);
        let job_path = path.clone();
        let job = Job::start(path.clone(), false, waker, move || {
            let export = || {
                write(&job_path, work, &job_stage)
                    .map(|()| job_path.clone())
                    .map_err(|e| format!("Could not write {}: {e}", job_path.display()))
            };
            // An export is background work: it leaves a core to the window, whose
            // frames waited behind the sweep's threads on a two-core machine.
            match background_pool() {
                Some(pool) => pool.install(export),
                None => export(),
            }
        });
        ExportJob {
            path,
            stage,
            started: Instant::now(),
            job,
        }
    }

    /// What the export is doing, for the status bar.
    #[must_use]
    pub fn status(&self) -> String {
        let stage = STAGES
            .get(usize::from(self.stage.load(Ordering::Relaxed)))
            .copied()
            .unwrap_or("writing");
        format!(
            "exporting {}: {stage} ({:.0} s)…",
            self.path.display(),
            self.started.elapsed().as_secs_f64()
        )
    }

    /// The written path, or the message why not, once the export has ended.
    pub fn poll(&mut self) -> Option<Result<PathBuf, String>> {
        match self.job.poll() {
            crate::job::Poll::Running => None,
            crate::job::Poll::Done(outcome) => Some(outcome),
            crate::job::Poll::Lost => Some(Err(format!(
                "Could not write {}: the export stopped unexpectedly",
                self.path.display()
            ))),
        }
    }
}

/// A thread pool one thread smaller than the machine (at least one thread).
fn background_pool() -> Option<rayon::ThreadPool> {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    rayon::ThreadPoolBuilder::new()
        .num_threads(cores.saturating_sub(1).max(1))
        .build()
        .ok()
}

fn write(path: &std::path::Path, work: Work, stage: &AtomicU8) -> std::io::Result<()> {
    match work {
        // The workbench offers no error-model table, the one table that needs the models.
        Work::Table { report, kind, tag } => {
            write_table_export(path, &tag, |out| kind.write(&report, &[], out))
        }
        Work::Svg {
            report,
            trial,
            sensor,
            kind,
            limits,
        } => {
            let bounds = Parameter::ALL.map(|p| {
                let limit = limits
                    .as_ref()?
                    .of(&sensor, RowKind::Position(p), &report.reference)?;
                limit.bias
            });
            let svg = sensor_plots_svg(&report, &trial, &sensor, kind, bounds);
            stage.store(WRITING, Ordering::Relaxed);
            boresight_io::output::write_atomically(path, |out| out.write_all(svg.as_bytes()))
        }
        Work::Report(work) => {
            let html = report_html(&work, stage)?;
            stage.store(WRITING, Ordering::Relaxed);
            boresight_io::output::write_atomically(path, |out| out.write_all(html.as_bytes()))
        }
    }
}

/// The trial report as `boresight analyze --report` writes it: with the order sweep
/// (run now if the workbench had none) and the error models when they were computed.
fn report_html(work: &ReportWork, stage: &AtomicU8) -> std::io::Result<String> {
    use boresight_io::report::html::{ReportInput, ReportRequest, ReportStage, build_report};
    let inputs = work
        .sources
        .iter()
        .map(|source| match source {
            Source::File(path) => ReportInput::File(path),
            Source::Memory { name, bytes } => ReportInput::Memory { name, bytes },
        })
        .collect();
    build_report(
        ReportRequest {
            corrected: &work.corrected,
            report: &work.report,
            sweep: work.sweep.as_deref(),
            error_models: work.error_models.as_deref().map(Vec::as_slice),
            first: work.first,
            limits: work.limits.as_deref(),
            produced_by: "the workbench".to_owned(),
            context: work.context.clone(),
            inputs,
        },
        |step| {
            let code = match step {
                ReportStage::Sweeping => SWEEPING,
                ReportStage::Hashing => HASHING,
                ReportStage::Drawing => DRAWING,
            };
            stage.store(code, Ordering::Relaxed);
        },
    )
}
