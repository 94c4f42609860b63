//! `screwkit report`: the HTML report of a graph file.

use crate::args::{GraphArgs, ReportArgs};
use crate::commands::load;
use crate::diagnostics::CliError;
use screwkit_report::{ReportError, TsdamError, TsdamOptions, generic_report};
use std::path::PathBuf;
use std::time::Instant;

pub fn report(a: ReportArgs) -> Result<(), CliError> {
    let Some(file) = a.file else {
        if !a.params.is_empty() {
            return Err(CliError::input(
                "--param needs a graph file: the TSDAM reproduction (what `screwkit report` builds with no FILE) uses the paper's inputs",
                "give a graph file, e.g. `screwkit report graphs/tsdam-ring.toml --param units=18`",
            ));
        }
        return tsdam(a.out);
    };
    let out = a
        .out
        .unwrap_or_else(|| screwkit_api::study::default_dir(&file));
    let graph = GraphArgs {
        file,
        closures: a.closures,
        params: a.params,
    };
    let (source, m) = load(&graph)?;
    let study = screwkit_api::study::reference_study(&m, &source, &graph.params)?;
    let files = generic_report(&m, &study)
        .map_err(|e| CliError::compute(format!("{}: {e}", source.name)))?;
    files.write(&out).map_err(|e| {
        CliError::input(
            format!("--out `{}`: {e}", out.display()),
            "give a directory you can write to with --out DIR",
        )
    })?;
    println!(
        "wrote {} ({} files)",
        out.join("index.html").display(),
        files.len()
    );
    Ok(())
}

/// The checkout the TSDAM reproduction reads (`graphs/`, `papers/tsdam/`): the working
/// directory or the nearest ancestor holding `papers/tsdam/paper.toml`, as `cargo run` from
/// anywhere inside the repository expects.
fn repository_root() -> Result<PathBuf, CliError> {
    const AUDIT: &str = "papers/tsdam/paper.toml";
    let cwd = std::env::current_dir().map_err(|e| {
        CliError::input(
            format!("the working directory: {e}"),
            "run `screwkit report` from inside the screwkit repository",
        )
    })?;
    cwd.ancestors()
        .find(|dir| dir.join(AUDIT).is_file() && dir.join("graphs").is_dir())
        .map(PathBuf::from)
        .ok_or_else(|| {
            CliError::input(
                format!(
                    "the TSDAM reproduction reads `{AUDIT}` and `graphs/`, and neither `{}` nor a directory above it has them",
                    cwd.display()
                ),
                "run `screwkit report` (no FILE) from inside the screwkit repository, or give a graph file to report on",
            )
        })
}

/// The default directory of the TSDAM reproduction.
pub const TSDAM_DIR: &str = "reports/tsdam";

/// The TSDAM paper reproduction into `out` (default `reports/tsdam/`): one progress line per
/// stage on stderr, where the page is on stdout.
pub fn tsdam(out: Option<PathBuf>) -> Result<(), CliError> {
    let out = out.unwrap_or_else(|| PathBuf::from(TSDAM_DIR));
    let start = Instant::now();
    let mut stage = 0usize;
    let mut progress = |what: &str| {
        stage += 1;
        eprintln!(
            "[{stage}/9 {:>5.1} s] {what}",
            start.elapsed().as_secs_f64()
        );
    };
    // The library computes (the audit's validation run, the deployment, the statistics); the
    // report crate renders what it computed.
    let options = TsdamOptions::in_repository(&repository_root()?);
    let data = screwkit_deployable::report_data::compute(&options, &mut progress)
        .map_err(|e| CliError::compute(format!("TSDAM reproduction: {e}")))?;
    let summary =
        screwkit_report::build_tsdam(&out, &data, &mut progress).map_err(|e| match e {
            TsdamError::Report(ReportError::Io { .. }) => CliError::input(
                e.to_string(),
                "give a directory you can write to with --out DIR",
            ),
            other => CliError::compute(format!("TSDAM reproduction: {other}")),
        })?;
    eprintln!(
        "done in {:.1} s: {} files; audit {} rows ({} reproduced, {} inconsistent, {} not-reproducible)",
        start.elapsed().as_secs_f64(),
        summary.files,
        summary.audit_rows,
        summary.reproduced,
        summary.inconsistent,
        summary.not_reproducible
    );
    if let Some(f) = &summary.deployment_failure {
        eprintln!("note: {f}");
    }
    println!("TSDAM reproduction written to {}", summary.index.display());
    Ok(())
}
