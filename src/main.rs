//! The `boresight` binary: no subcommand opens the workbench, a subcommand runs the CLI.

use std::process::ExitCode;

use boresight::cli::{EXIT_USAGE, parse_cli, run};

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let cli = match parse_cli() {
        Ok(cli) => cli,
        // --help and --version print to stdout and succeed; anything else is a usage
        // error with a status of its own (2 means a file cannot be loaded).
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(EXIT_USAGE);
        }
    };
    match cli.command {
        Some(command) => run(command),
        None => open_gui(),
    }
}

#[cfg(feature = "gui")]
fn open_gui() -> ExitCode {
    match boresight_app::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("boresight: cannot open the window: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(not(feature = "gui"))]
fn open_gui() -> ExitCode {
    eprintln!("boresight: built without the `gui` feature; use `boresight analyze` or `boresight simulate`");
    ExitCode::FAILURE
}
