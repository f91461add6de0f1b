//! `analyze --session` and `--save-session`: what an analysis runs on, from the command
//! line, from a session file, or from both (a flag given on the command line wins over
//! the session's value; files given with `--session` re-point its inputs).

use std::path::{Path, PathBuf};

use super::exit::{CliError, EXIT_LOAD_ERROR};
use boresight_core::error::LoadError;
use boresight_core::load_context::LoadContext;
use boresight_core::settings::Method;
use boresight_core::{CorrectedTrial, Settings, correct_trial};
use boresight_io::load::profile::ImportProfile;
use boresight_io::load::rename::Renames;
use boresight_io::load::{LoadOptions, load_paths_with};
use boresight_io::user_files::input_hash::KnownHashes;
use boresight_io::user_files::session::{
    InputState, SessionFile, SessionInput, SessionParts, session_folder,
};

/// Everything one analysis runs on.
#[derive(Debug, Clone)]
pub struct Plan {
    pub files: Vec<PathBuf>,
    pub settings: Settings,
    pub method: Method,
    pub profiles: Vec<ImportProfile>,
    pub date: Option<i64>,
    pub rename: Option<PathBuf>,
    /// The limits of acceptance against tolerances.
    pub limits: Option<PathBuf>,
    /// The name in Parquet exports.
    pub trial: String,
}

impl Plan {
    /// What this plan tells the load beside its files, for the summary and the report.
    #[must_use]
    pub fn context(&self) -> LoadContext {
        LoadContext {
            trial: self.trial.clone(),
            date_days: self.date,
            profiles: self.profiles.iter().map(ImportProfile::shown_name).collect(),
            rename_file: self.rename.as_ref().map(|p| p.display().to_string()),
        }
    }

    /// Loads the renames, then loads and corrects the input files (method §1–§2, §11–§13).
    ///
    /// # Errors
    /// A file that cannot be loaded (exit 2).
    pub fn load(&self) -> Result<CorrectedTrial, CliError> {
        let options = LoadOptions {
            profiles: self.profiles.clone(),
            date: self.date,
            renames: read_renames(self.rename.as_deref())?,
        };
        load_paths_with(&self.files, options)
            .map(correct_trial)
            .map_err(|e| CliError::load(&e))
    }
}

/// The renames file, when one is given.
///
/// # Errors
/// It cannot be read or is damaged (exit 2).
pub fn read_renames(path: Option<&Path>) -> Result<Option<Renames>, CliError> {
    path.map(Renames::from_path)
        .transpose()
        .map_err(|e| CliError::load(&e))
}

/// The argument ids of `analyze` a session's values give way to.
const SESSION_FLAGS: [&str; 10] = [
    "reference",
    "order",
    "window",
    "spans",
    "robust",
    "method",
    "profiles",
    "date",
    "rename",
    "limits",
];

/// The ids of `analyze`'s arguments the user typed (not defaults), so that a session's
/// values give way only to those.
#[must_use]
pub fn typed_flags(matches: &clap::ArgMatches) -> Vec<String> {
    SESSION_FLAGS
        .iter()
        .filter(|id| matches.value_source(id) == Some(clap::parser::ValueSource::CommandLine))
        .map(|id| (*id).to_owned())
        .collect()
}

/// The plan of `analyze --session`: the session's values, but for the flags typed
/// (`own` holds the command line's values, `typed` the ids of the flags typed).
///
/// # Errors
/// The session file cannot be read; an input of the session is missing or changed
/// (exit 2).
pub fn with_session(own: Plan, session_path: &Path, typed: &[String]) -> Result<Plan, CliError> {
    let session = SessionFile::read(session_path).map_err(|e| CliError::load(&e))?;
    let folder = session_folder(session_path);
    let typed = |id: &str| typed.iter().any(|t| t == id);
    let files = if own.files.is_empty() {
        session
            .inputs
            .iter()
            .map(|input| checked(session_path, &folder, input))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        own.files
    };
    let rename = if typed("rename") {
        own.rename
    } else {
        session
            .renames
            .as_ref()
            .map(|input| checked(session_path, &folder, input))
            .transpose()?
    };
    let limits = if typed("limits") {
        own.limits
    } else {
        session
            .limits
            .as_ref()
            .map(|input| checked(session_path, &folder, input))
            .transpose()?
    };
    let saved = session.settings;
    let settings = Settings {
        reference: if typed("reference") {
            own.settings.reference
        } else {
            saved.reference
        },
        order: if typed("order") {
            own.settings.order
        } else {
            saved.order
        },
        window_len: if typed("window") {
            own.settings.window_len
        } else {
            saved.window_len
        },
        windows: if typed("spans") {
            own.settings.windows
        } else {
            saved.windows
        },
        robust: if typed("robust") {
            own.settings.robust
        } else {
            saved.robust
        },
    };
    Ok(Plan {
        files,
        settings,
        method: if typed("method") {
            own.method
        } else {
            session.method
        },
        profiles: if typed("profiles") {
            own.profiles
        } else {
            session.profiles
        },
        date: if typed("date") { own.date } else { session.date },
        rename,
        limits,
        trial: own.trial,
    })
}

/// The session's input where it is now, if it is still the file that was saved.
fn checked(session_path: &Path, folder: &Path, input: &SessionInput) -> Result<PathBuf, CliError> {
    let resolved = input.resolve(folder, &KnownHashes::default());
    let problem = match resolved.state {
        InputState::Same => return Ok(resolved.path),
        InputState::Missing => "is missing",
        InputState::Changed => "has changed since the session was saved (its SHA-256 differs)",
    };
    Err(CliError {
        status: EXIT_LOAD_ERROR,
        message: format!(
            "{}: input {} {problem}; give the files after --session to re-point them",
            session_path.display(),
            resolved.path.display()
        ),
    })
}

/// The plan as a session file to be written at `path`, its inputs relative to it.
///
/// # Errors
/// An input cannot be read for its hash (exit 2).
pub fn session_of(path: &Path, plan: &Plan) -> Result<SessionFile, CliError> {
    let parts = SessionParts {
        inputs: plan.files.clone(),
        settings: plan.settings.clone(),
        method: plan.method,
        profiles: plan.profiles.clone(),
        renames: plan.rename.clone(),
        limits: plan.limits.clone(),
        date: plan.date,
        view: serde_json::Value::Null,
    };
    SessionFile::of(path, parts, &KnownHashes::default(), |_, _| {}).map_err(|unreadable| {
        CliError::load(&LoadError::file(
            &unreadable.path.display().to_string(),
            format!("cannot read for the session's hash: {}", unreadable.error),
        ))
    })
}
