//! The commands: read the graph, call the library crates, print.

use crate::args::{Cli, Command, GraphArgs, LoopFormat, LoopsArgs, MobilityArgs, SymmetryArg};
use crate::diagnostics::CliError;
use screwkit_api::symmetry::{Symmetry, file_mobility};
use screwkit_graph::{LoopClosure, Mechanism, ParamOverride, Source, Topology};
use screwkit_kinematics::KinematicsError;

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Some(Command::Mobility(a)) => mobility(a),
        Some(Command::Loops(a)) => loops(a),
        Some(Command::Solve(a)) => crate::solve::solve(a),
        Some(Command::Export(a)) => crate::export::export(a),
        Some(Command::Simulate(a)) => crate::simulate::simulate(a),
        Some(Command::Report(a)) => crate::report::report(a),
        Some(Command::Sweep(a)) => crate::sweep::sweep(a),
        Some(Command::Structure(a)) => crate::structure::structure(a),
        Some(Command::Validate(a)) => crate::validate::validate(a),
        Some(Command::Import(a)) => crate::import::import(a),
        Some(Command::Tolerance(a)) => crate::tolerance::tolerance(a),
        Some(Command::Bench(a)) => crate::bench::bench(a),
        None => crate::report::tsdam(None),
    }
}

/// Read and resolve a graph file; every failure becomes an input error with its span.
pub fn load(args: &GraphArgs) -> Result<(Source, Mechanism), CliError> {
    let source = read_source(args)?;
    let overrides = param_overrides(&args.params)?;
    let mechanism = resolve(&source, &overrides)?;
    Ok((source, mechanism))
}

/// A graph file's text — a URDF or MJCF model's imported, named as the user gave the model.
pub fn read_source(args: &GraphArgs) -> Result<Source, CliError> {
    crate::import::graph_source(&args.file, args.closures.as_deref())
}

/// Read a file's text; bytes that are not UTF-8 are an error at the first bad one.
pub fn read_text(file: &std::path::Path, what: &str) -> Result<Source, CliError> {
    Ok(screwkit_api::load::read_text(file, what)?)
}

/// The `--param NAME=VALUE` overrides.
pub fn param_overrides(params: &[String]) -> Result<Vec<ParamOverride>, CliError> {
    Ok(screwkit_api::load::param_overrides(params)?)
}

/// Resolve a graph file's text with param overrides.
pub fn resolve(source: &Source, overrides: &[ParamOverride]) -> Result<Mechanism, CliError> {
    Ok(screwkit_api::load::resolve(source, overrides)?)
}

pub fn kinematics_error(e: KinematicsError, source: &Source) -> CliError {
    screwkit_api::load::kinematics_error(e, source).into()
}

/// The relative rank tolerance of `--tolerance`: strictly between 0 and 1.
pub fn check_tolerance(tolerance: f64) -> Result<(), CliError> {
    Ok(screwkit_api::load::check_tolerance(tolerance)?)
}

fn mobility(a: MobilityArgs) -> Result<(), CliError> {
    check_tolerance(a.tolerance)?;
    let source = read_source(&a.graph)?;
    let overrides = param_overrides(&a.graph.params)?;
    let symmetry = match a.symmetry {
        SymmetryArg::Auto => Symmetry::Auto,
        SymmetryArg::Off => Symmetry::Off,
    };
    let analysis = file_mobility(&source, &overrides, a.tolerance, symmetry, a.spectrum)?;
    if let Some(note) = &analysis.note {
        eprintln!("note: {note}");
    }
    if a.json {
        println!("{}", analysis.to_json());
    } else {
        print!("{}", analysis.to_text());
    }
    Ok(())
}

fn loops(a: LoopsArgs) -> Result<(), CliError> {
    let (_, m) = load(&a.graph)?;
    let topology = Topology::new(&m);
    let closure = LoopClosure::new(&m, &topology);
    match a.format {
        LoopFormat::Text => print!("{}", closure.to_text()),
        LoopFormat::Latex => print!("{}", closure.to_latex()),
        LoopFormat::Json => println!("{}", closure.to_json()),
    }
    Ok(())
}
