//! How a command fails: one message and the exit status it carries. Every failure is
//! a [`CliError`], printed once by `cli::run`.

use boresight_core::input_match::{InputMismatch, input_mismatches};
use boresight_core::trial::Trial;
use boresight_core::{AnalysisError, LoadError};

/// Exit status for bad command-line arguments (sysexits' EX_USAGE).
pub const EXIT_USAGE: u8 = 64;
/// Exit status for a file that cannot be loaded.
pub const EXIT_LOAD_ERROR: u8 = 2;
/// Exit status for an analysis that cannot run with these settings.
pub const EXIT_ANALYSIS_ERROR: u8 = 3;
/// Exit status for an output that cannot be written.
pub const EXIT_WRITE_ERROR: u8 = 4;

/// Why a command failed: the one line to print and the exit status.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    pub status: u8,
    pub message: String,
}

impl CliError {
    #[must_use]
    pub fn load(error: &LoadError) -> Self {
        CliError {
            status: EXIT_LOAD_ERROR,
            message: error.to_string(),
        }
    }

    #[must_use]
    pub fn analysis(error: &AnalysisError) -> Self {
        CliError {
            status: EXIT_ANALYSIS_ERROR,
            message: format!("boresight: analysis error: {error}"),
        }
    }

    /// Inputs that do not fit together, refused: every mismatch on the one line, and
    /// the flag that accepts them (the under-way ship's message names its own).
    #[must_use]
    pub fn mismatched(mismatches: &[InputMismatch]) -> Self {
        let all: Vec<String> = mismatches.iter().map(ToString::to_string).collect();
        let flag = if mismatches.iter().all(InputMismatch::needs_level_ship) {
            ""
        } else {
            ". Give --allow-unmounted to analyse anyway"
        };
        CliError {
            status: EXIT_ANALYSIS_ERROR,
            message: format!("boresight: analysis error: {}{flag}", all.join("; ")),
        }
    }

    /// [`CliError::mismatched`] for the mismatches not allowed: names and clocks by
    /// `allow_unmounted`, a ship under way without attitude by `level_ship`.
    ///
    /// # Errors
    /// The trial's inputs do not fit together and that is not allowed.
    pub fn refuse_mismatched(trial: &Trial, allow_unmounted: bool, level_ship: bool) -> Result<(), Self> {
        let refused: Vec<InputMismatch> = input_mismatches(trial)
            .into_iter()
            .filter(|m| {
                if m.needs_level_ship() {
                    !level_ship
                } else {
                    !allow_unmounted
                }
            })
            .collect();
        if refused.is_empty() {
            Ok(())
        } else {
            Err(Self::mismatched(&refused))
        }
    }

    #[must_use]
    pub fn write(what: &str, error: &std::io::Error) -> Self {
        CliError {
            status: EXIT_WRITE_ERROR,
            message: format!("boresight: cannot write {what}: {error}"),
        }
    }

    /// A failed write to stdout; `reader_gone` when stdout's reader closed it (`| head`).
    /// That reader wants no more: the command ends there, quietly and successfully, as
    /// the shell's own tools do (Rust ignores SIGPIPE, so the write returns `BrokenPipe`
    /// instead of ending the process).
    #[must_use]
    pub fn stdout(error: &std::io::Error, reader_gone: bool) -> Self {
        if reader_gone {
            CliError {
                status: 0,
                message: String::new(),
            }
        } else {
            Self::write("to stdout", error)
        }
    }

    /// Whether this is [`CliError::stdout`]'s quiet end, which `cli::run` neither prints
    /// nor turns into a failure.
    #[must_use]
    pub fn is_quiet_end(&self) -> bool {
        self.status == 0
    }
}
