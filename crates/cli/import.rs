//! `screwkit import`, and URDF and MJCF models wherever a graph file is read: the model is
//! imported (crates/interop) into graph-file text, which the command then reads as it reads a
//! graph file. What the import leaves out or merges is said on stderr as `note:` lines.

use crate::args::ImportArgs;
use crate::commands::read_text;
use crate::diagnostics::CliError;
use screwkit_graph::Source;
use screwkit_interop::{Format, ImportError, ImportErrorKind, InFile};
use std::path::Path;

const WHAT: &str =
    "a graph file (TOML), a URDF (.urdf) or an MJCF (.xml), e.g. graphs/four-bar.toml";

/// The graph-file text of `file`: the file itself, or the import of a URDF (with `closures`)
/// or MJCF model, named as the user gave the model so that outputs name it.
pub fn graph_source(file: &Path, closures: Option<&Path>) -> Result<Source, CliError> {
    let model = read_text(file, WHAT)?;
    let format = Format::of(file, &model.text);
    if format == Format::Graph {
        if closures.is_some() {
            return Err(CliError::input(
                format!(
                    "--closures is for URDF models, and `{}` is a graph file",
                    model.name
                ),
                "give the loops of a graph file as its own [[joint]] tables, and drop --closures",
            ));
        }
        return Ok(model);
    }
    imported(format, &model, closures)
}

/// `screwkit import FILE [--closures C.toml] [--out OUT.toml]`.
pub fn import(a: ImportArgs) -> Result<(), CliError> {
    let model = read_text(&a.file, "a URDF (.urdf) or MJCF (.xml) model")?;
    let format = Format::of(&a.file, &model.text);
    if format == Format::Graph {
        return Err(CliError::input(
            format!(
                "`{}` is not a URDF (.urdf) or MJCF (.xml) model",
                model.name
            ),
            "import reads URDF and MJCF models by their extension; a graph file (TOML) needs no import",
        ));
    }
    let source = imported(format, &model, a.closures.as_deref())?;
    match &a.out {
        None => {
            print!("{}", source.text);
            Ok(())
        }
        Some(path) => std::fs::write(path, &source.text).map_err(|e| {
            CliError::input(
                format!("cannot write `{}`: {e}", path.display()),
                "give --out a path in a directory that exists and that you may write to",
            )
        }),
    }
}

/// Import `model`, print the notes, and check that the graph file loads.
fn imported(format: Format, model: &Source, closures: Option<&Path>) -> Result<Source, CliError> {
    let closures = closures
        .map(|c| {
            read_text(
                c,
                "a closure file (TOML), e.g. graphs/interop/four-bar.closures.toml",
            )
        })
        .transpose()?;
    let imported = screwkit_interop::import(format, model, closures.as_ref())
        .map_err(|e| import_error(e, model, closures.as_ref()))?;
    for n in &imported.notes {
        eprintln!("note: {}: {n}", model.name);
    }
    let source = Source::new(model.name.clone(), imported.toml);
    // The readers check what the graph format checks, so this is a second line of defence: an
    // error here is the importer's, shown in the text it wrote.
    if let Err(e) = screwkit_graph::load(&source, &[]) {
        let written = Source::new(format!("{} (as imported)", model.name), source.text.clone());
        return Err(CliError::graph(e, Some(&written)));
    }
    Ok(source)
}

/// An import error, located and underlined in the file it is in, as graph-file errors are;
/// a closure open at the reference is a model screwkit cannot assemble (exit 1).
fn import_error(e: ImportError, model: &Source, closures: Option<&Source>) -> CliError {
    let source = match (e.file, closures) {
        (InFile::Closures, Some(c)) => c,
        _ => model,
    };
    let err = CliError::located(
        source,
        e.span.clone(),
        &e.message,
        &e.label,
        &e.help,
        &format!("{:?}", e.kind),
    );
    match (e.kind, err) {
        (ImportErrorKind::Open, CliError::Input(r)) => CliError::Compute(r),
        (_, err) => err,
    }
}
