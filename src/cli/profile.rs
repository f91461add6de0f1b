//! `boresight profile`: a skeleton import profile of one file's header, to fill in.

use std::path::PathBuf;

use clap::Args;

use super::exit::{CliError, EXIT_USAGE, EXIT_WRITE_ERROR};
use super::{export, print, refuse_overwrites};

use boresight_io::load::profile::{TextLayout, detect_skip_lines, guess_encoding};
use boresight_io::load::text_encoding::TextEncoding;
use boresight_io::output::input_guard::InputGuard;

#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// The file to describe (its header is read).
    pub file: PathBuf,
    /// Write the profile here (default: stdout). An existing file is never replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Lines before the header row (a vendor's preamble). Default: the first line
    /// after which every row has as many fields as it.
    #[arg(long = "skip-lines")]
    pub skip_lines: Option<u64>,
    /// The file's text encoding (windows-1252, latin-1, utf-8, ...). Default: UTF-8,
    /// or Windows-1252 for a file that is not UTF-8.
    #[arg(long)]
    pub encoding: Option<String>,
}

/// How the skeleton reads FILE: the encoding and preamble given, or found. What was
/// found is said on stderr, for the user to check.
fn layout_of(args: &ProfileArgs, name: &str, bytes: &[u8]) -> Result<TextLayout, CliError> {
    let encoding = if let Some(label) = &args.encoding {
        Some(TextEncoding::named(label).map_err(|why| CliError {
            status: EXIT_USAGE,
            message: format!("boresight: --encoding: {why}"),
        })?)
    } else {
        let guess = guess_encoding(bytes);
        if let Some(guess) = guess {
            eprintln!(
                "boresight: {name} is not UTF-8: read as {}; if its names look wrong, give --encoding",
                guess.name()
            );
        }
        guess
    };
    let layout = TextLayout {
        encoding,
        ..TextLayout::default()
    };
    if let Some(skip_lines) = args.skip_lines {
        return Ok(TextLayout { skip_lines, ..layout });
    }
    let skip_lines = detect_skip_lines(name, bytes, layout).map_err(|e| CliError::load(&e))?;
    if skip_lines > 0 {
        eprintln!(
            "boresight: {name}: the header is taken to be line {} (the rows after it have as many fields as it; the lines before do not): \"skip_lines\": {skip_lines}; give --skip-lines if it is another",
            skip_lines + 1
        );
    }
    Ok(TextLayout { skip_lines, ..layout })
}

/// A skeleton import profile for one file, to stdout or a new file.
pub(crate) fn run_profile(args: &ProfileArgs) -> Result<(), CliError> {
    use boresight_core::error::LoadError;
    use boresight_io::load::profile::{Preview, skeleton_profile};
    let name = args.file.display().to_string();
    let bytes = std::fs::read(&args.file)
        .map_err(|e| CliError::load(&LoadError::file(&name, format!("cannot read file: {e}"))))?;
    let preview =
        Preview::of(&name, &bytes, layout_of(args, &name, &bytes)?, 0).map_err(|e| CliError::load(&e))?;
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
