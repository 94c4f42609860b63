//! The `screwkit` command line: a thin shell over the library crates.
//!
//! Parsing arguments, reading files, printing, and mapping errors to exit codes (2: bad usage or
//! input, 1: a computation that failed) happen here and nowhere else.

mod args;
mod bench;
mod commands;
mod diagnostics;
mod export;
mod import;
mod progress;
mod report;
mod simulate;
mod solve;
mod structure;
mod sweep;
mod tolerance;
mod validate;

use clap::Parser;

fn main() -> std::process::ExitCode {
    restore_default_sigpipe();
    diagnostics::install();
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => diagnostics::report(e),
    }
}

/// Rust ignores SIGPIPE, which turns a closed pipe (`screwkit loops FILE | head`) into a panic
/// inside `print!`; command-line tools conventionally end quietly instead.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: resetting a signal's disposition to the default before any threads start.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
