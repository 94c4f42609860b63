//! Studies: the computations a paper's claims are answered from, run once each through the
//! kinematics and structure libraries — the same calls the CLI makes for `mobility --json`,
//! `solve --json`, `simulate` and `structure --json` — and their results as trees ([`Node`]) addressed by the paths of that JSON.
//!
//! The CLI builds its JSON itself (crates/cli/commands.rs `mobility_json`, solve.rs
//! `state_json`, simulate.rs `row`), so the same structure is built here from the same library
//! results, numbers only (the mechanism's name and the inputs' labels are not values).

use crate::error::{PaperError, PaperErrorKind as K, Span};
use crate::tree::{Node, Shape, Type};
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology};
use screwkit_kinematics::{
    InvalidTrajectory, Kinematics, KinematicsError, Mobility, MotionState, Profile, Trajectory,
    TrajectorySpec,
};
mod results;
pub use results::{mobility_tree, simulate_tree, solve_tree, structure_shape, structure_tree};
use screwkit_structure::analyse;
use screwkit_structure::from_mechanism::{BuildError, build};

use std::path::PathBuf;
use std::sync::Arc;

/// A `[[study]]`.
#[derive(Debug, Clone)]
pub struct Study {
    /// Its id, which claims name (`STUDY.PATH`).
    pub id: String,
    /// The table's span in the file.
    pub span: Span,
    /// The id's span.
    pub id_span: Span,
    /// Resolved against the paper's directory.
    pub graph: PathBuf,
    /// As written.
    pub graph_text: String,
    /// The path's span.
    pub graph_span: Span,
    /// The `--param` overrides of the graph file.
    pub params: Vec<Override>,
    /// What it computes.
    pub task: Task,
    /// The task's span.
    pub task_span: Span,
    /// A note shown with it.
    pub note: Option<String>,
}

/// A `params` entry: a `--param` override.
#[derive(Debug, Clone)]
pub struct Override {
    /// The param.
    pub name: String,
    /// Its value, as a graph-file expression.
    pub value: String,
    /// Where it is in the file.
    pub span: Span,
}

/// `J = V` in `set`, `rate`, `accel` (SI).
#[derive(Debug, Clone)]
pub struct Assign {
    /// The joint freedom.
    pub joint: String,
    /// Its value (rad or m, per second for a rate, per second² for an acceleration).
    pub value: f64,
    /// Where it is in the file.
    pub span: Span,
}

#[derive(Debug, Clone)]
/// What a study computes.
pub enum Task {
    /// `screwkit mobility` at the reference.
    Mobility {
        /// Relative rank tolerance.
        rank_tolerance: f64,
        /// Whether to run the finite-mobility analysis (`finite = false` skips it: its fields
        /// are null; it steps the solver and costs seconds at a large singular configuration).
        finite: bool,
    },
    /// `screwkit solve`: one configuration with its motion.
    Solve {
        /// The inputs' values.
        set: Vec<Assign>,
        /// Their rates.
        rate: Vec<Assign>,
        /// Their accelerations.
        accel: Vec<Assign>,
        /// `inputs`: the input joints (default: the file's `[input]`, else the `set` joints).
        inputs: Vec<(String, Span)>,
    },
    /// A named measurement plugin ([`crate::measure`]).
    Measure {
        /// The plugin's name.
        name: String,
        /// The name's span.
        name_span: Span,
        /// The study's other fields, for the plugin.
        options: crate::measure::Options,
    },
    /// `screwkit simulate`: a driven motion of one input.
    Simulate {
        /// The driven joint freedom.
        input: String,
        /// Its span.
        input_span: Span,
        /// Start value (rad or m).
        from: f64,
        /// End value.
        to: f64,
        /// Duration (s).
        duration: f64,
        /// Time steps (steps + 1 samples).
        steps: usize,
        /// The motion profile.
        profile: Profile,
    },
    /// The latched structure at the configuration `set` reaches (`screwkit structure`).
    Structure {
        /// The inputs' values that reach the configuration.
        set: Vec<Assign>,
        /// How many of the lowest natural frequencies.
        modes: usize,
    },
}

/// Natural frequencies a structure study computes unless it says `modes = K`.
pub const DEFAULT_MODES: usize = 6;

impl Task {
    /// The task's name as `paper.toml` writes it.
    pub fn name(&self) -> &'static str {
        match self {
            Task::Mobility { .. } => "mobility",
            Task::Solve { .. } => "solve",
            Task::Simulate { .. } => "simulate",
            Task::Structure { .. } => "structure",
            Task::Measure { .. } => "measure",
        }
    }
}

/// A study with its graph loaded and its inputs checked: ready to give its shape and run.
pub struct Prepared {
    /// The graph file's text.
    pub source: Source,
    /// The resolved mechanism (with the study's overrides).
    pub mechanism: Mechanism,
    /// Its spanning tree and loops.
    pub topology: Topology,
    /// Solve and simulate: the kinematics with the solve's inputs chosen.
    pub kinematics: Option<Kinematics>,
    /// Solve: one target, rate and acceleration per input.
    pub targets: [Vec<f64>; 3],
}

/// The `params` overrides as the graph crate takes them.
pub fn overrides(s: &Study) -> Vec<ParamOverride> {
    s.params
        .iter()
        .map(|o| ParamOverride {
            name: o.name.clone(),
            value: o.value.clone(),
        })
        .collect()
}

/// Choose and check the inputs (solve) or the driven joint (simulate); every problem is an
/// error at the study's field.
pub fn prepare(s: &Study, source: Source, mechanism: Mechanism) -> Result<Prepared, PaperError> {
    let topology = Topology::new(&mechanism);
    let mut prepared = Prepared {
        source,
        mechanism,
        topology,
        kinematics: None,
        targets: Default::default(),
    };
    let bad = |e: KinematicsError, at: &Span, what: &str| {
        PaperError::new(K::UnknownJoint, format!("study `{}`: {what}: {e}", s.id))
            .at(at.clone(), "here")
            .help("name joint freedoms of the graph file (`screwkit loops FILE` lists them)")
    };
    match &s.task {
        Task::Mobility { .. } | Task::Measure { .. } => {}
        Task::Solve { .. } | Task::Structure { .. } => {
            let none = Vec::new();
            let (set, rate, accel, inputs) = match &s.task {
                Task::Solve {
                    set,
                    rate,
                    accel,
                    inputs,
                } => (set, rate, accel, inputs),
                Task::Structure { set, .. } => (set, &none, &none, &Vec::new()),
                _ => unreachable!("matched above"),
            };
            let mut k = Kinematics::new(&prepared.mechanism, &prepared.topology)
                .map_err(|e| bad(e, &s.graph_span, "the graph"))?;
            if !inputs.is_empty() {
                let labels: Vec<String> = inputs.iter().map(|i| i.0.clone()).collect();
                k.set_inputs(&labels)
                    .map_err(|e| bad(e, &inputs[0].1, "inputs"))?;
            } else if k.inputs.is_empty() {
                let labels: Vec<String> = set.iter().map(|a| a.joint.clone()).collect();
                k.set_inputs(&labels).map_err(|e| bad(e, &s.span, "set"))?;
            }
            for (slot, given, field) in [(0, set, "set"), (1, rate, "rate"), (2, accel, "accel")] {
                let mut out = vec![0.0; k.inputs.len()];
                for a in given {
                    let f = k.freedom(&a.joint).map_err(|e| bad(e, &a.span, field))?;
                    let Some(i) = k.inputs.iter().position(|&x| x == f) else {
                        let names: Vec<&str> = k
                            .inputs
                            .iter()
                            .map(|&f| k.model.freedoms[f].label.as_str())
                            .collect();
                        return Err(PaperError::new(
                            K::UnknownJoint,
                            format!(
                                "study `{}`: `{field}.{}`: `{}` is not an input (inputs: {})",
                                s.id,
                                a.joint,
                                a.joint,
                                names.join(", ")
                            ),
                        )
                        .at(a.span.clone(), "not an input")
                        .help("drive it by naming the inputs: inputs = [\"O2\", \"O4\"]"));
                    };
                    out[i] = a.value;
                }
                prepared.targets[slot] = out;
            }
            prepared.kinematics = Some(k);
        }
        Task::Simulate {
            input, input_span, ..
        } => {
            let k = Kinematics::new(&prepared.mechanism, &prepared.topology)
                .map_err(|e| bad(e, &s.graph_span, "the graph"))?;
            k.freedom(input).map_err(|e| bad(e, input_span, "input"))?;
            prepared.kinematics = Some(k);
        }
    }
    Ok(prepared)
}

const MOBILITY_FIELDS: [&str; 14] = [
    "bodies",
    "joints",
    "freedoms",
    "loops",
    "rank",
    "mobility",
    "redundant_constraints",
    "gruebler_kutzbach",
    "singular",
    "finite_mobility",
    "idle_freedoms",
    "tolerance",
    "smallest_kept_sigma",
    "largest_dropped_sigma",
];

/// The shape of a generic task's result, before it runs (a measurement gives its own:
/// [`crate::measure::Measurement::shape`]).
pub fn shape(s: &Study, p: &Prepared) -> Shape {
    let num = || Shape::Leaf(Type::Num);
    let vector = || Shape::Leaf(Type::Vector);
    let map = |v: Vec<(&str, Shape)>| {
        Shape::Map(v.into_iter().map(|(k, s)| (k.to_string(), s)).collect())
    };
    match &s.task {
        // Not reached: measure studies have no graph and are shaped by their plugin.
        Task::Measure { .. } => Shape::Map(Vec::new()),
        Task::Mobility { .. } => {
            let mut fields: Vec<(&str, Shape)> =
                MOBILITY_FIELDS.iter().map(|f| (*f, num())).collect();
            fields.push(("singular_values", Shape::Leaf(Type::List)));
            fields.extend([
                ("length_scale", num()),
                ("branches", num()),
                ("rank_nearby", num()),
            ]);
            map(fields)
        }
        Task::Solve { .. } => {
            let k = p.kinematics.as_ref().expect("prepared");
            let m = &k.model;
            let joints = Shape::Map(
                m.freedoms
                    .iter()
                    .map(|f| {
                        (
                            f.label.clone(),
                            map(vec![("q", num()), ("qd", num()), ("qdd", num())]),
                        )
                    })
                    .collect(),
            );
            let points = Shape::Map(
                m.point_ids
                    .iter()
                    .map(|id| {
                        (
                            id.clone(),
                            map(vec![
                                ("position", vector()),
                                ("velocity", vector()),
                                ("acceleration", vector()),
                            ]),
                        )
                    })
                    .collect(),
            );
            let rotation = map(vec![("0", vector()), ("1", vector()), ("2", vector())]);
            let bodies = Shape::Map(
                m.body_names
                    .iter()
                    .map(|b| {
                        (
                            b.clone(),
                            map(vec![
                                ("rotation", rotation.clone()),
                                ("translation", vector()),
                                ("angular_velocity", vector()),
                                ("angular_acceleration", vector()),
                            ]),
                        )
                    })
                    .collect(),
            );
            map(vec![
                ("converged", num()),
                ("residual", num()),
                ("iterations", num()),
                ("steps", num()),
                ("idle_freedoms", num()),
                ("joints", joints),
                ("points", points),
                ("bodies", bodies),
            ])
        }
        Task::Structure { modes, .. } => structure_shape(&p.mechanism, *modes),
        Task::Simulate { .. } => {
            let k = p.kinematics.as_ref().expect("prepared");
            let m = &k.model;
            let series = |item: Type| {
                Shape::Leaf(Type::Series {
                    study: s.id.clone(),
                    item: Box::new(item),
                })
            };
            let joints = Shape::Map(
                m.freedoms
                    .iter()
                    .map(|f| {
                        (
                            f.label.clone(),
                            map(vec![
                                ("q", series(Type::Num)),
                                ("qd", series(Type::Num)),
                                ("qdd", series(Type::Num)),
                            ]),
                        )
                    })
                    .collect(),
            );
            let points = Shape::Map(
                m.point_ids
                    .iter()
                    .map(|id| {
                        (
                            id.clone(),
                            map(vec![
                                ("position", series(Type::Vector)),
                                ("velocity", series(Type::Vector)),
                                ("acceleration", series(Type::Vector)),
                            ]),
                        )
                    })
                    .collect(),
            );
            map(vec![
                ("t", series(Type::Num)),
                ("joints", joints),
                ("points", points),
            ])
        }
    }
}

/// Why a study could not be computed: bad input (the paper's fault: exit 2 at the study) or a
/// computation that failed (exit 1).
#[derive(Debug)]
pub enum RunError {
    /// The paper's fault: exit status 2, at the study.
    Input(String),
    /// A computation that failed: exit status 1.
    Compute(String),
}

fn kin(e: KinematicsError, source: &Source) -> RunError {
    if e.is_input_error() {
        RunError::Input(format!("{}: {e}", source.name))
    } else {
        RunError::Compute(format!("{}: {e}", source.name))
    }
}

/// Run a generic task (a measurement runs through its plugin).
pub fn run(s: &Study, p: &Prepared) -> Result<Node, RunError> {
    match &s.task {
        Task::Measure { name, .. } => Err(RunError::Compute(format!(
            "the measurement `{name}` runs through its plugin, not a graph file"
        ))),
        Task::Mobility {
            rank_tolerance,
            finite,
        } => {
            let mob = Mobility::at_reference(
                &p.mechanism,
                &p.topology,
                *rank_tolerance,
                screwkit_kinematics::Par::Seq,
            )
            .map_err(|e| kin(e, &p.source))?;
            // As `screwkit mobility`: the finite analysis steps the dense solver, so above the
            // dense size it is not analysed and its fields are null.
            let finite = if *finite && mob.within_dense_limit() {
                Some(
                    screwkit_kinematics::singular::at_reference(
                        &p.mechanism,
                        &p.topology,
                        *rank_tolerance,
                    )
                    .map_err(|e| kin(e, &p.source))?,
                )
            } else {
                None
            };
            Ok(mobility_tree(&mob, finite.as_ref()))
        }
        Task::Solve { .. } => {
            let k = p.kinematics.as_ref().expect("prepared");
            let [targets, rates, accels] = &p.targets;
            let config = k
                .position(&k.reference(), targets)
                .map_err(|e| kin(e, &p.source))?;
            let state = k
                .motion(&config.q, rates, accels)
                .map_err(|e| kin(e, &p.source))?;
            Ok(solve_tree(
                k,
                &state,
                config.residual,
                config.iterations,
                config.steps,
            ))
        }
        Task::Structure { set, modes } => {
            let k = p.kinematics.as_ref().expect("prepared");
            let [targets, ..] = &p.targets;
            // As `screwkit structure`: the reference configuration unless `set` moves it.
            let q = if set.is_empty() {
                k.reference()
            } else {
                k.position(&k.reference(), targets)
                    .map_err(|e| kin(e, &p.source))?
                    .q
            };
            let spec = p.mechanism.structure.clone().unwrap_or_default();
            let st = build(&p.mechanism, k, &q, &spec).map_err(|e| match e {
                BuildError::Input(g) => RunError::Input(format!("{}: {g}", p.source.name)),
                BuildError::Kinematics(e) => kin(e, &p.source),
                BuildError::Structure(e) => RunError::Compute(format!("{}: {e}", p.source.name)),
            })?;
            let analysis = analyse(&st, *modes)
                .map_err(|e| RunError::Compute(format!("{}: {e}", p.source.name)))?;
            Ok(structure_tree(&st, &analysis))
        }
        Task::Simulate {
            input,
            from,
            to,
            duration,
            steps,
            profile,
            ..
        } => {
            let k = p.kinematics.as_ref().expect("prepared");
            let spec = TrajectorySpec {
                input: input.clone(),
                from: *from,
                to: *to,
                duration: *duration,
                steps: *steps,
                profile: *profile,
            };
            let traj = Trajectory::new(k, spec).map_err(|e| match e {
                InvalidTrajectory::Input(k) => kin(k, &p.source),
                other => RunError::Input(other.to_string()),
            })?;
            let samples = traj.run(|_| {}).map_err(|e| {
                let what = format!(
                    "{}: the simulation stopped {} ({} of {} samples computed)",
                    p.source.name,
                    e.failure,
                    e.samples.len(),
                    traj.len()
                );
                if e.samples.is_empty()
                    && e.kinematics().is_some_and(KinematicsError::is_input_error)
                {
                    RunError::Input(what)
                } else {
                    RunError::Compute(what)
                }
            })?;
            let t: Arc<[f64]> = samples.iter().map(|s| s.t).collect();
            let states: Vec<&MotionState> = samples.iter().map(|s| &s.state).collect();
            Ok(simulate_tree(traj.kinematics(), t, &states))
        }
    }
}
