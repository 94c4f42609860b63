//! `screwkit validate`: a paper's claims checked against screwkit's computations, by rule.

use crate::args::ValidateArgs;
use crate::diagnostics::CliError;
use screwkit_validate::{ValidateError, name_of, paper_file};
use std::path::PathBuf;

pub fn validate(a: ValidateArgs) -> Result<(), CliError> {
    let file = paper_file(&a.path);
    let out = a
        .out
        .unwrap_or_else(|| PathBuf::from("reports").join(name_of(&file)));
    // Every paper may use the measurement plugins this build has (the TSDAM's).
    let tsdam = screwkit_deployable::measure::TsdamMeasurements::new();
    let outcome = screwkit_validate::validate_with(&file, &tsdam.list()).map_err(error)?;
    let report = &outcome.report;
    let files = screwkit_report::validation_report(report)
        .map_err(|e| CliError::compute(format!("{}: {e}", file.display())))?;
    files.write(&out).map_err(|e| {
        CliError::input(
            format!("--out `{}`: {e}", out.display()),
            "give a directory you can write to with --out DIR",
        )
    })?;
    let c = report.counts;
    println!(
        "{}: {} claims: {} reproduced, {} inconsistent, {} not-reproducible",
        file.display(),
        c.claims,
        c.reproduced,
        c.inconsistent,
        c.not_reproducible
    );
    println!(
        "wrote {} and {}",
        out.join("index.html").display(),
        out.join("audit.csv").display()
    );
    Ok(())
}

fn error(e: ValidateError) -> CliError {
    match e {
        ValidateError::Read { .. } => CliError::input(
            e.to_string(),
            "give a paper directory holding paper.toml, or the file itself, e.g. papers/classic-linkages",
        ),
        ValidateError::Paper { file, error } => CliError::located(
            &file,
            error.span.clone(),
            &error.message,
            &error.label,
            &error.help,
            &format!("{:?}", error.kind),
        ),
        ValidateError::Graph {
            study,
            file,
            mut error,
        } => {
            error.message = format!("{} (the graph of study `{study}`)", error.message);
            CliError::graph(*error, Some(&file))
        }
        ValidateError::Study { .. } | ValidateError::Evaluation { .. } => {
            CliError::compute(e.to_string())
        }
    }
}
