//! `boresight profile`: a skeleton import profile of one file's header, to fill in.

use std::path::PathBuf;

use clap::Args;

use super::exit::{CliError, EXIT_WRITE_ERROR};
use super::{export, print, refuse_overwrites};

use boresight_io::output::input_guard::InputGuard;

#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// The file to describe (its header is read).
    pub file: PathBuf,
    /// Write the profile here (default: stdout). An existing file is never replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A skeleton import profile for one file, to stdout or a new file.
pub(crate) fn run_profile(args: &ProfileArgs) -> Result<(), CliError> {
    use boresight_core::error::LoadError;
    use boresight_io::load::profile::{Preview, skeleton_profile};
    let name = args.file.display().to_string();
    let bytes = std::fs::read(&args.file)
        .map_err(|e| CliError::load(&LoadError::file(&name, format!("cannot read file: {e}"))))?;
    let preview = Preview::of(&name, &bytes, None, 0).map_err(|e| CliError::load(&e))?;
    if preview.header.is_empty() {
        return Err(CliError::load(&LoadError::at(
            &name,
            1,
            1,
            "file is empty (no header row)",
        )));
    }
    let stem = args
        .file
        .file_stem()
        .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
    let text = skeleton_profile(&stem, &preview);
    let Some(out) = &args.out else {
        return print(&text);
    };
    refuse_overwrites(&InputGuard::of([&args.file]), &[out.as_path()])?;
    if out.exists() {
        return Err(CliError {
            status: EXIT_WRITE_ERROR,
            message: format!(
                "boresight: {} exists and is not replaced; choose another path, or delete it first",
                out.display()
            ),
        });
    }
    export(out, |w| w.write_all(text.as_bytes()))?;
    eprintln!(
        "boresight: wrote {}; fill in its columns, then: boresight analyze … --profile {}",
        out.display(),
        out.display()
    );
    Ok(())
}
