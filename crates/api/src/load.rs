//! Reading a graph file with param overrides, and the errors of the library crates said as the
//! commands say them (the file named, input or computation).
//!
//! Owns: the file read (UTF-8 checked), URDF and MJCF models read as their imported graph-file
//! text ([`graph_source`]), `NAME=VALUE` overrides, the resolution of the file, the mapping of a
//! [`KinematicsError`] to an [`Error`], the rank tolerance check. Not: the importers themselves
//! (crates/interop), printing the import's notes (the edges).

use crate::Error;
use screwkit_graph::{Mechanism, ParamOverride, Source};
use screwkit_interop::{Format, ImportError, ImportErrorKind, InFile};
use screwkit_kinematics::KinematicsError;
use std::path::Path;

/// Read a file's text; bytes that are not UTF-8 are an error at the first bad one.
pub fn read_text(file: &Path, what: &str) -> Result<Source, Error> {
    let bytes = std::fs::read(file).map_err(|e| {
        Error::input(
            format!("cannot read `{}`: {e}", file.display()),
            format!("give the path of {what}"),
        )
    })?;
    Source::from_bytes(file.display().to_string(), bytes)
        .map_err(|e| Error::graph(e.error, Some(&e.source)))
}

const MODEL: &str =
    "a graph file (TOML), a URDF (.urdf) or an MJCF (.xml), e.g. graphs/four-bar.toml";

/// A model read as graph-file text, with what its import left out or merged.
#[derive(Debug, Clone)]
pub struct ModelSource {
    /// The graph file's text, named as the user gave the model (so outputs name it).
    pub source: Source,
    /// The importer's notes (empty for a graph file).
    pub notes: Vec<String>,
}

/// The graph-file text of `file`: the file itself, or the import of a URDF (with `closures`,
/// its loops) or MJCF model, by extension (or the root element).
pub fn graph_source(file: &Path, closures: Option<&Path>) -> Result<ModelSource, Error> {
    let model = read_text(file, MODEL)?;
    let format = Format::of(file, &model.text);
    if format == Format::Graph {
        if closures.is_some() {
            return Err(Error::input(
                format!(
                    "--closures is for URDF models, and `{}` is a graph file",
                    model.name
                ),
                "give the loops of a graph file as its own [[joint]] tables, and drop --closures",
            ));
        }
        return Ok(ModelSource {
            source: model,
            notes: Vec::new(),
        });
    }
    imported(format, &model, closures)
}

/// Import `model` (a URDF or MJCF, not a graph file) and check that the graph file loads.
pub fn imported(
    format: Format,
    model: &Source,
    closures: Option<&Path>,
) -> Result<ModelSource, Error> {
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
    let source = Source::new(model.name.clone(), imported.toml);
    // The readers check what the graph format checks, so this is a second line of defence: an
    // error here is the importer's, shown in the text it wrote.
    if let Err(e) = screwkit_graph::load(&source, &[]) {
        let written = Source::new(format!("{} (as imported)", model.name), source.text.clone());
        return Err(Error::graph(e, Some(&written)));
    }
    Ok(ModelSource {
        source,
        notes: imported.notes,
    })
}

/// An import error, located in the file it is in; a closure open at the reference is a model
/// screwkit cannot assemble (a failed computation, exit 1).
fn import_error(e: ImportError, model: &Source, closures: Option<&Source>) -> Error {
    let file = match (e.file, closures) {
        (InFile::Closures, Some(c)) => c,
        _ => model,
    };
    Error::Located(Box::new(crate::error::Located {
        file: file.clone(),
        span: e.span.clone(),
        message: e.message.clone(),
        label: e.label.clone(),
        help: e.help.clone(),
        code: format!("{:?}", e.kind),
        compute: e.kind == ImportErrorKind::Open,
    }))
}

/// The `NAME=VALUE` overrides.
pub fn param_overrides(params: &[String]) -> Result<Vec<ParamOverride>, Error> {
    params
        .iter()
        .map(|p| ParamOverride::parse(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Error::graph(e, None))
}

/// Resolve a graph file's text with param overrides.
pub fn resolve(source: &Source, overrides: &[ParamOverride]) -> Result<Mechanism, Error> {
    screwkit_graph::load(source, overrides).map_err(|e| {
        if e.span.is_none() && e.kind == screwkit_graph::ErrorKind::BadOverride {
            Error::graph(e, None)
        } else {
            Error::graph(e, Some(source))
        }
    })
}

/// A failure of the kinematics, named by the file it is about.
pub fn kinematics_error(e: KinematicsError, source: &Source) -> Error {
    match e {
        KinematicsError::Graph(g) => Error::graph(g, Some(source)),
        other if other.is_input_error() => {
            Error::input(format!("{}: {other}", source.name), input_help(&other))
        }
        other => Error::compute(format!("{}: {other}", source.name)),
    }
}

fn input_help(e: &KinematicsError) -> String {
    match e {
        KinematicsError::Underactuated { .. } => {
            "add inputs to the file's [input] or name them with --input (see `screwkit mobility`)"
                .to_string()
        }
        KinematicsError::Branch(_) => {
            "`screwkit mobility FILE` numbers the motion branches through a singular configuration; \
             choose one with --branch K, or drive an input that only one branch moves"
                .to_string()
        }
        _ => "see --help for how inputs are named".to_string(),
    }
}

/// The relative rank tolerance of `--tolerance`: strictly between 0 and 1.
pub fn check_tolerance(tolerance: f64) -> Result<(), Error> {
    if tolerance > 0.0 && tolerance < 1.0 {
        Ok(())
    } else {
        Err(Error::input(
            format!("--tolerance {tolerance} is not between 0 and 1"),
            "the tolerance is relative to the largest singular value, e.g. 1e-9",
        ))
    }
}

/// An `--out` file whose directory does not exist, refused before anything is computed (the
/// help names `example`, e.g. `motion.csv`).
pub fn check_out_dir(out: &Path, example: &str) -> Result<(), Error> {
    let dir = out.parent().filter(|d| !d.as_os_str().is_empty());
    if dir.is_some_and(|d| !d.is_dir()) {
        return Err(Error::input(
            format!("--out `{}`: the directory does not exist", out.display()),
            format!("give a file in an existing directory, e.g. --out {example}"),
        ));
    }
    Ok(())
}

/// A graph file as a cyclically symmetric ring's template, without expanding its copies
/// (see [`screwkit_graph::load_cyclic`]): memory O(module + N numbers) at any count.
pub fn resolve_cyclic(
    source: &Source,
    overrides: &[ParamOverride],
) -> Result<screwkit_graph::CyclicLoad, Error> {
    screwkit_graph::load_cyclic(source, overrides).map_err(|e| {
        if e.span.is_none() && e.kind == screwkit_graph::ErrorKind::BadOverride {
            Error::graph(e, None)
        } else {
            Error::graph(e, Some(source))
        }
    })
}
