//! The commands: read the graph, call the library crates, print.

use crate::args::{Cli, Command, GraphArgs, LoopFormat, LoopsArgs, MobilityArgs};
use crate::diagnostics::CliError;
use screwkit_api::MobilityAnalysis;
use screwkit_api::mobility::finite_not_analysed;
use screwkit_graph::{LoopClosure, Mechanism, ParamOverride, Source, Topology};
use screwkit_kinematics::{FiniteMobility, KinematicsError, Mobility, SelfStress};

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
    let (source, m) = load(&a.graph)?;
    let analysis = MobilityAnalysis::at_reference(&m, a.tolerance, &source)?;
    if a.json {
        println!("{}", analysis.to_json());
    } else {
        print!(
            "{}",
            mobility_text(
                &analysis.mobility,
                analysis.finite.as_ref(),
                analysis.stress.as_ref()
            )
        );
    }
    Ok(())
}

/// Freedoms whose rate along a unit tangent counts as zero: a tangent on a degenerate part of the
/// cone (A02: the lines where cells stay flat) is found to about 1e-6 only.
const STILL: f64 = 1e-4;

/// At most this many labels are named in a list; the rest are counted.
const NAMED: usize = 12;

fn label_list(labels: &[&str]) -> String {
    let mut out = labels
        .iter()
        .take(NAMED)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if labels.len() > NAMED {
        out.push_str(&format!(" and {} more", labels.len() - NAMED));
    }
    out
}

/// "    branch 2 (dimension 1, rank deficient along it: first order 2 nearby): O#2, Q#2 … turn;
/// O0, P0, O#1 … stay". The freedoms that stay are read off the branch's first tangent.
fn branch_lines(f: &FiniteMobility) -> String {
    let mut out = String::new();
    for (i, b) in f.branch_list.iter().enumerate() {
        let rank = if b.rank_deficient {
            format!(
                "rank deficient along it: first order {} nearby",
                b.first_order_nearby
            )
        } else {
            "regular nearby".to_string()
        };
        out.push_str(&format!(
            "    branch {} (dimension {}, {rank})",
            i + 1,
            b.dimension
        ));
        if let Some(t) = b.tangents.first() {
            let (turn, stay): (Vec<&str>, Vec<&str>) = (
                t.components
                    .iter()
                    .filter(|(_, x)| x.abs() > STILL)
                    .map(|(l, _)| l.as_str())
                    .collect(),
                t.components
                    .iter()
                    .filter(|(_, x)| x.abs() <= STILL)
                    .map(|(l, _)| l.as_str())
                    .collect(),
            );
            out.push_str(&format!(": {} turn", label_list(&turn)));
            if !stay.is_empty() {
                out.push_str(&format!("; {} stay", label_list(&stay)));
            }
        }
        out.push('\n');
    }
    out
}

/// "3 states of self-stress, carried by O2 (3), A (3); not by R1, SA (releasing those leaves
/// the mobility unchanged)".
fn self_stress_text(s: &SelfStress) -> String {
    let loaded: Vec<String> = s
        .carried
        .iter()
        .filter(|j| j.states > 0)
        .map(|j| format!("{} ({})", j.joint, j.states))
        .collect();
    let unloaded: Vec<&str> = s.unloaded().collect();
    let mut out = format!(
        "  states of self-stress: {}, carried by {}",
        s.states,
        loaded.join(", ")
    );
    if !unloaded.is_empty() {
        out.push_str(&format!(
            "; not by {} (releasing those leaves the mobility unchanged)",
            unloaded.join(", ")
        ));
    }
    out.push('\n');
    out
}

fn sci(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_string(), |v| format!("{v:.3e}"))
}

fn mobility_text(m: &Mobility, f: Option<&FiniteMobility>, stress: Option<&SelfStress>) -> String {
    let mut out = format!("{}\n", m.mechanism);
    if let Some(w) = m.rank_warning() {
        out.push_str(&format!("  WARNING: {w}\n"));
    }
    out.push_str(&format!(
        "  bodies {}, joints {} ({} freedoms), independent loops {}\n",
        m.bodies, m.joints, m.freedoms, m.loops
    ));
    out.push_str(&format!(
        "  rank of the {}×{} loop-closure screw matrix: {}\n",
        6 * m.loops,
        m.freedoms,
        m.rank
    ));
    out.push_str(&format!(
        "    singular values / largest ({}): smallest kept {}, largest dropped {} (tolerance {:e}",
        m.method,
        sci(m.smallest_kept_sigma),
        sci(m.largest_dropped_sigma),
        m.tolerance
    ));
    let gap = m.gap();
    if gap.is_finite() {
        out.push_str(&format!(", gap {gap:.1e})\n"));
    } else {
        out.push_str(")\n");
    }
    out.push_str(&format!("  mobility (first order): {}\n", m.mobility));
    out.push_str(&format!(
        "  redundant constraints: {}\n",
        m.redundant_constraints
    ));
    if let Some(s) = stress.filter(|s| s.states > 0) {
        out.push_str(&self_stress_text(s));
    }
    let gk = m.gruebler_kutzbach;
    let note = if gk == m.mobility as i64 {
        "agrees"
    } else {
        "differs: the counting formula ignores the special geometry"
    };
    out.push_str(&format!("  Grübler–Kutzbach count: {gk} ({note})\n"));
    match f {
        Some(f) => {
            out.push_str(&format!("  finite mobility: {}\n", f.summary()));
            if f.singular {
                out.push_str(&branch_lines(f));
            }
        }
        None => out.push_str(&format!("  finite mobility: {}\n", finite_not_analysed(m))),
    }
    out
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
