//! What the long-running commands share at the terminal: a progress bar on stderr (only when
//! stderr is a terminal, so pipes and tests see clean output) and writing stdout where a
//! closed pipe (`… | head`) is not an error.

use crate::diagnostics::CliError;
use std::io::{IsTerminal, Write as _};

/// A bar of `len` steps drawn on stderr with indicatif's `template`, or None when stderr is not
/// a terminal.
pub fn progress_bar(len: usize, template: &str) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    Some(bar)
}

/// `text` on stdout; a reader that closed the pipe early is not an error.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|_| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::compute(format!("cannot write the output: {e}"))),
    }
}
