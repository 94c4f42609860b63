//! `screwkit import`, and URDF and MJCF models wherever a graph file is read: the model is
//! imported (crates/interop) into graph-file text, which the command then reads as it reads a
//! graph file. What the import leaves out or merges is said on stderr as `note:` lines.

use crate::args::ImportArgs;
use crate::commands::read_text;
use crate::diagnostics::CliError;
use screwkit_api::load::{ModelSource, imported};
use screwkit_graph::Source;
use screwkit_interop::Format;
use std::path::Path;

/// The graph-file text of `file` (a graph file, or a URDF with `closures` or an MJCF model
/// imported), the import's notes said on stderr.
pub fn graph_source(file: &Path, closures: Option<&Path>) -> Result<Source, CliError> {
    let model = screwkit_api::load::graph_source(file, closures)?;
    Ok(noted(model))
}

/// The model's text, its import's notes said on stderr.
pub fn noted(model: ModelSource) -> Source {
    for n in &model.notes {
        eprintln!("note: {}: {n}", model.source.name);
    }
    model.source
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
    let source = noted(imported(format, &model, a.closures.as_deref())?);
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
