//! The commands: read the graph, call the library crates, print.

use crate::args::{Cli, Command, GraphArgs, LoopFormat, LoopsArgs, MobilityArgs};
use crate::diagnostics::CliError;
use screwkit_graph::{LoopClosure, Mechanism, ParamOverride, Source, Topology};
use screwkit_kinematics::constraint::ConstraintMatrix;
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
    let bytes = std::fs::read(file).map_err(|e| {
        CliError::input(
            format!("cannot read `{}`: {e}", file.display()),
            format!("give the path of {what}"),
        )
    })?;
    Source::from_bytes(file.display().to_string(), bytes)
        .map_err(|e| CliError::graph(e.error, Some(&e.source)))
}

/// The `--param NAME=VALUE` overrides.
pub fn param_overrides(params: &[String]) -> Result<Vec<ParamOverride>, CliError> {
    params
        .iter()
        .map(|p| ParamOverride::parse(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::graph(e, None))
}

/// Resolve a graph file's text with param overrides.
pub fn resolve(source: &Source, overrides: &[ParamOverride]) -> Result<Mechanism, CliError> {
    screwkit_graph::load(source, overrides).map_err(|e| {
        if e.span.is_some() {
            CliError::graph(e, Some(source))
        } else if e.kind == screwkit_graph::ErrorKind::BadOverride {
            CliError::graph(e, None)
        } else {
            CliError::graph(e, Some(source))
        }
    })
}

pub fn kinematics_error(e: KinematicsError, source: &Source) -> CliError {
    match e {
        KinematicsError::Graph(g) => CliError::graph(g, Some(source)),
        other if other.is_input_error() => {
            CliError::input(format!("{}: {other}", source.name), input_help(&other))
        }
        other => CliError::compute(format!("{}: {other}", source.name)),
    }
}

fn input_help(e: &KinematicsError) -> String {
    match e {
        KinematicsError::Underactuated { .. } => {
            "add inputs to the file's [input] or name them with --input (see `screwkit mobility`)"
                .to_string()
        }
        _ => "see --help for how inputs are named".to_string(),
    }
}

/// The relative rank tolerance of `--tolerance`: strictly between 0 and 1.
pub fn check_tolerance(tolerance: f64) -> Result<(), CliError> {
    if tolerance > 0.0 && tolerance < 1.0 {
        Ok(())
    } else {
        Err(CliError::input(
            format!("--tolerance {tolerance} is not between 0 and 1"),
            "the tolerance is relative to the largest singular value, e.g. 1e-9",
        ))
    }
}

fn mobility(a: MobilityArgs) -> Result<(), CliError> {
    check_tolerance(a.tolerance)?;
    let (source, m) = load(&a.graph)?;
    let topology = Topology::new(&m);
    let mob = Mobility::at_reference(&m, &topology, a.tolerance)
        .map_err(|e| kinematics_error(e, &source))?;
    // The finite-mobility analysis steps the dense solver; above the size where the rank itself
    // is decided sparse it would take minutes, so it is reported as not analysed.
    let finite = if mob.method == "dense SVD" {
        Some(
            screwkit_kinematics::singular::at_reference(&m, &topology, a.tolerance)
                .map_err(|e| kinematics_error(e, &source))?,
        )
    } else {
        None
    };
    // Which joints carry the redundant constraints: a full SVD of the same matrix, so only
    // where the rank itself was decided dense.
    let stress = if mob.method == "dense SVD" {
        let c =
            ConstraintMatrix::reference(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
        Some(
            SelfStress::from_matrix(&m, &topology, &c, mob.rank)
                .map_err(|e| kinematics_error(e, &source))?,
        )
    } else {
        None
    };
    if a.json {
        println!("{}", mobility_json(&mob, finite.as_ref(), stress.as_ref()));
    } else {
        print!("{}", mobility_text(&mob, finite.as_ref(), stress.as_ref()));
    }
    Ok(())
}

/// Why the finite mobility was not analysed.
fn finite_not_analysed(m: &Mobility) -> String {
    format!(
        "not analysed: the {}×{} loop-closure matrix is above the {:.0e} entries up to which the rank is decided by dense SVD, and the finite-mobility test steps the dense solver",
        6 * m.loops,
        m.freedoms,
        screwkit_kinematics::mobility::DENSE_RANK_ENTRIES as f64
    )
}

/// The contract's fields (in its order), then ours. Without a finite-mobility analysis its
/// fields are null and `finite_mobility_note` says why.
fn mobility_json(
    m: &Mobility,
    f: Option<&FiniteMobility>,
    stress: Option<&SelfStress>,
) -> serde_json::Value {
    let mut v = serde_json::json!({
        "mechanism": m.mechanism,
        "bodies": m.bodies,
        "joints": m.joints,
        "freedoms": m.freedoms,
        "loops": m.loops,
        "rank": m.rank,
        "mobility": m.mobility,
        "redundant_constraints": m.redundant_constraints,
        "gruebler_kutzbach": m.gruebler_kutzbach,
        "singular": f.map(|f| f.singular),
        "finite_mobility": f.map(|f| f.finite),
        "idle_freedoms": f.map(|f| f.idle_freedoms),
        "tolerance": m.tolerance,
        "smallest_kept_sigma": m.smallest_kept_sigma,
        "largest_dropped_sigma": m.largest_dropped_sigma,
        "singular_values": m.singular_values,
        "length_scale": m.length_scale,
        "method": m.method,
    });
    let fields = v.as_object_mut().expect("an object");
    match f {
        Some(f) => {
            fields.insert("branches".into(), serde_json::json!(f.branches));
            fields.insert("rank_nearby".into(), serde_json::json!(f.rank_nearby));
            fields.insert("branch_list".into(), branch_list_json(f));
        }
        None => {
            fields.insert("finite_mobility_note".into(), finite_not_analysed(m).into());
        }
    }
    fields.insert("rank_warning".into(), serde_json::json!(m.rank_warning()));
    fields.insert("self_stress".into(), serde_json::json!(stress));
    if stress.is_none() {
        fields.insert(
            "self_stress_note".into(),
            "not analysed: the rank was decided by the sparse iteration, which finds no basis of the states"
                .into(),
        );
    }
    v
}

/// The branches through the configuration, numbered from 1 as `--branch K` takes them.
fn branch_list_json(f: &FiniteMobility) -> serde_json::Value {
    let list: Vec<serde_json::Value> = f
        .branch_list
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let tangents: Vec<serde_json::Map<String, serde_json::Value>> = b
                .tangents
                .iter()
                .map(|t| {
                    t.components
                        .iter()
                        .map(|(l, x)| (l.clone(), serde_json::json!(x)))
                        .collect()
                })
                .collect();
            serde_json::json!({
                "branch": i + 1,
                "dimension": b.dimension,
                "rank_deficient": b.rank_deficient,
                "rank_nearby": b.rank_nearby,
                "first_order_nearby": b.first_order_nearby,
                "cone_dimension": b.cone_dimension,
                "tangents": tangents,
            })
        })
        .collect();
    serde_json::Value::Array(list)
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
