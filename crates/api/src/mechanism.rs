//! [`Mechanism`]: a model loaded from its file, owning everything the commands derive from it.
//!
//! The graph crate's `Mechanism` is the resolved file; its `Topology` (spanning tree and cycle
//! basis) and the kinematics' `Kinematics` (numeric model, geometry, inputs) are built from
//! it. Call sites used to carry the three side by side; this owns them — the topology built
//! once on load, the kinematics on first use — and answers the commands' questions with the
//! same calls, messages and documents as the CLI and the Python package (both are thin faces of
//! this type).
//!
//! ```
//! use screwkit_api::{Mechanism, SolveRequest};
//!
//! let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let m = Mechanism::load(root.join("graphs/four-bar.toml"))?;
//! assert_eq!(m.mobility(1e-9)?.mobility.mobility, 1);
//!
//! // The crank 90° past the reference, turning at 1 rad/s.
//! let s = m.solve(&SolveRequest::new().set("O2", 90f64.to_radians()).rate("O2", 1.0))?;
//! assert!(s.solved.config.residual < 1e-12);
//! # Ok::<(), screwkit_api::Error>(())
//! ```

use crate::Error;
use crate::load::{ModelSource, graph_source, kinematics_error, param_overrides, resolve};
use crate::mobility::MobilityAnalysis;
use crate::solve::{Solved, choose_inputs, per_input};
use screwkit_graph::{LoopClosure, Source, Topology};
use screwkit_kinematics::{InverseDynamics, Kinematics, Sample, Trajectory, TrajectorySpec};
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// A mechanism loaded from a graph file (or a URDF or MJCF model), with its topology and, on
/// first use, its kinematics.
pub struct Mechanism {
    source: Source,
    notes: Vec<String>,
    graph: screwkit_graph::Mechanism,
    topology: Topology,
    kinematics: OnceLock<Result<Arc<Kinematics>, Error>>,
}

impl Mechanism {
    /// Load a graph file, a URDF (without closures: a tree) or an MJCF model with the file's
    /// own params.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        Self::load_with(path, &[], None)
    }

    /// Load with param overrides (`"units=18"`, `"theta=60 deg"`, as `--param`) and, for a
    /// URDF, its closure file.
    pub fn load_with(
        path: impl AsRef<Path>,
        params: &[String],
        closures: Option<&Path>,
    ) -> Result<Self, Error> {
        let model = graph_source(path.as_ref(), closures)?;
        Self::from_model(model, params)
    }

    /// A mechanism from graph-file text already read (and the notes of its import, if any).
    pub fn from_model(model: ModelSource, params: &[String]) -> Result<Self, Error> {
        let graph = resolve(&model.source, &param_overrides(params)?)?;
        let topology = Topology::new(&graph);
        Ok(Self {
            source: model.source,
            notes: model.notes,
            graph,
            topology,
            kinematics: OnceLock::new(),
        })
    }

    /// The file's text, named as the user gave it.
    pub fn source(&self) -> &Source {
        &self.source
    }

    /// What the import of a URDF or MJCF model left out or merged (empty for a graph file).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The resolved graph: bodies, joints, params, points, inputs.
    pub fn graph(&self) -> &screwkit_graph::Mechanism {
        &self.graph
    }

    /// The spanning tree and the independent loops.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The kinematics with the file's `[input]` (built on first use, then shared).
    pub fn kinematics(&self) -> Result<Arc<Kinematics>, Error> {
        self.kinematics
            .get_or_init(|| {
                Kinematics::new(&self.graph, &self.topology)
                    .map(Arc::new)
                    .map_err(|e| kinematics_error(e, &self.source))
            })
            .clone()
    }

    /// The loop-closure equations of the cycle basis.
    pub fn loop_closure(&self) -> LoopClosure<'_> {
        LoopClosure::new(&self.graph, &self.topology)
    }

    /// The mobility at the reference configuration (`screwkit mobility`), ranks decided at
    /// `tolerance` relative to the largest singular value.
    pub fn mobility(&self, tolerance: f64) -> Result<MobilityAnalysis, Error> {
        crate::load::check_tolerance(tolerance)?;
        MobilityAnalysis::at_reference(&self.graph, tolerance, &self.source)
    }

    /// One configuration with its motion (`screwkit solve`), and its inverse dynamics when
    /// asked (`solve --dynamics`).
    pub fn solve(&self, request: &SolveRequest) -> Result<Solution, Error> {
        let (params, inverse) = solve_checks(
            &request.sensitivity,
            request.dynamics,
            &self.graph,
            &self.source,
        )?;
        let k = self.kinematics()?;
        solve_with(
            &self.graph,
            &self.source,
            k,
            request,
            &params,
            inverse.as_ref(),
        )
    }

    /// A driven motion (`screwkit simulate`): every sample, or the error where it stopped.
    pub fn simulate(&self, spec: TrajectorySpec) -> Result<(Arc<Kinematics>, Vec<Sample>), Error> {
        crate::simulate::check_settings(spec.steps, spec.duration)?;
        let k = self.kinematics()?;
        let input = spec.input.clone();
        let traj = Trajectory::new(&k, spec)
            .map_err(|e| crate::simulate::invalid(e, &self.source, &input))?;
        let samples = traj.run(|_| {}).map_err(|e| {
            crate::simulate::stopped(&e, &traj, &self.source, "no trajectory was returned")
        })?;
        let k = Arc::new(traj.kinematics().clone());
        Ok((k, samples))
    }

    /// The scatter of the points under the params' errors (`screwkit tolerance`).
    pub fn tolerance(
        &self,
        request: &crate::tolerance::Request,
    ) -> Result<crate::tolerance::Tolerance, Error> {
        request.analyse(&self.graph, &self.source)
    }
}

/// What [`Mechanism::solve`] is asked: the inputs' values, rates and accelerations by joint
/// label (SI units), and the inputs when not the file's `[input]`.
#[derive(Debug, Clone, Default)]
pub struct SolveRequest {
    /// The inputs' values by joint freedom label (`--set`).
    pub set: Vec<(String, f64)>,
    /// The inputs' rates (`--rate`; 0 for those not named).
    pub rate: Vec<(String, f64)>,
    /// The inputs' accelerations (`--accel`; 0 for those not named).
    pub accel: Vec<(String, f64)>,
    /// The inputs, when not the file's `[input]` (`--input`).
    pub input: Vec<String>,
    /// Params to take the exact derivatives in (`solve --sensitivity`).
    pub sensitivity: Vec<String>,
    /// At a singular reference, the motion branch to leave along (`--branch K`, numbered
    /// from 1 as `mobility` lists them).
    pub branch: Option<usize>,
    /// Also the drive forces, energies and joint wrenches (`solve --dynamics`).
    pub dynamics: bool,
}

impl SolveRequest {
    /// Nothing set: the reference configuration, at rest.
    pub fn new() -> Self {
        Self::default()
    }

    /// The value of input `joint` (a displacement from the reference: rad or m).
    pub fn set(mut self, joint: &str, value: f64) -> Self {
        self.set.push((joint.to_string(), value));
        self
    }

    /// The rate of input `joint` (rad/s or m/s).
    pub fn rate(mut self, joint: &str, value: f64) -> Self {
        self.rate.push((joint.to_string(), value));
        self
    }

    /// The acceleration of input `joint` (rad/s² or m/s²).
    pub fn accel(mut self, joint: &str, value: f64) -> Self {
        self.accel.push((joint.to_string(), value));
        self
    }

    /// Also the exact derivatives of the state with respect to `param`.
    pub fn sensitivity(mut self, param: &str) -> Self {
        self.sensitivity.push(param.to_string());
        self
    }

    /// Leave a singular reference along motion branch `k` (numbered from 1 as `mobility`
    /// lists them).
    pub fn branch(mut self, k: usize) -> Self {
        self.branch = Some(k);
        self
    }

    /// Also the inverse dynamics: drive forces, energies and joint wrenches.
    pub fn dynamics(mut self) -> Self {
        self.dynamics = true;
        self
    }

    /// The inputs, instead of the file's `[input]`.
    pub fn inputs(mut self, joints: &[&str]) -> Self {
        self.input = joints.iter().map(|j| j.to_string()).collect();
        self
    }
}

/// A solve request as typed on the command line: `J=V` assignments (numbers or expressions
/// of numbers, `90deg`, `pi/2`) parsed once the file is known to make a mechanism.
#[derive(Debug, Clone, Default)]
pub struct SolveText {
    /// `--set J=V`.
    pub set: Vec<String>,
    /// `--rate J=V`.
    pub rate: Vec<String>,
    /// `--accel J=V`.
    pub accel: Vec<String>,
    /// `--input J,…`.
    pub input: Vec<String>,
    /// `--sensitivity P`.
    pub sensitivity: Vec<String>,
    /// `--branch K`.
    pub branch: Option<usize>,
    /// `--dynamics`.
    pub dynamics: bool,
}

impl SolveText {
    /// `screwkit solve` of the resolved file `m`: the `--sensitivity` params and the mass
    /// properties are checked first, then the kinematics is built, the assignments parsed and
    /// the configuration solved.
    pub fn solve(&self, m: &screwkit_graph::Mechanism, source: &Source) -> Result<Solution, Error> {
        let (params, inverse) = solve_checks(&self.sensitivity, self.dynamics, m, source)?;
        let topology = Topology::new(m);
        let k = Kinematics::new(m, &topology).map_err(|e| kinematics_error(e, source))?;
        let parse = |texts: &[String], flag: &str| {
            texts
                .iter()
                .map(|s| crate::solve::assignment(s, flag))
                .collect::<Result<Vec<_>, _>>()
        };
        let request = SolveRequest {
            set: parse(&self.set, "--set")?,
            rate: parse(&self.rate, "--rate")?,
            accel: parse(&self.accel, "--accel")?,
            input: self.input.clone(),
            sensitivity: Vec::new(),
            branch: self.branch,
            dynamics: self.dynamics,
        };
        solve_with(m, source, Arc::new(k), &request, &params, inverse.as_ref())
    }
}

/// What a solve checks before anything is solved: the `--sensitivity` params (repeats
/// dropped) and, when `dynamics`, the mass properties (a file without them is an input error,
/// whatever the kinematics would say).
fn solve_checks(
    sensitivity: &[String],
    dynamics: bool,
    m: &screwkit_graph::Mechanism,
    source: &Source,
) -> Result<(Vec<String>, Option<InverseDynamics>), Error> {
    let params = crate::solve::sensitivity_params(sensitivity, m, source)?;
    let inverse = dynamics
        .then(|| crate::dynamics::inverse_dynamics(m, source))
        .transpose()?;
    Ok((params, inverse))
}

/// The solve of `request` with the kinematics `k` of `m` (its inputs replaced when the request
/// names others or the file has none), the sensitivities to `params`, and the inverse dynamics
/// when `inverse` is given.
fn solve_with(
    m: &screwkit_graph::Mechanism,
    source: &Source,
    mut k: Arc<Kinematics>,
    request: &SolveRequest,
    params: &[String],
    inverse: Option<&InverseDynamics>,
) -> Result<Solution, Error> {
    if !request.input.is_empty() || k.inputs.is_empty() || request.branch.is_some() {
        let mut chosen = (*k).clone();
        choose_inputs(&mut chosen, &request.input, &request.set, source)?;
        chosen.branch = request.branch;
        k = Arc::new(chosen);
    }
    let targets = per_input(&k, &request.set, "--set", source)?;
    let rates = per_input(&k, &request.rate, "--rate", source)?;
    let accels = per_input(&k, &request.accel, "--accel", source)?;
    let solved = crate::solve::solve(&k, &targets, &rates, &accels, source)?;
    let sensitivities = params
        .iter()
        .map(|p| {
            k.sensitivity(m, &solved.state, p)
                .map_err(|e| crate::solve::sensitivity_error(e, source))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let dynamics = inverse
        .map(|inv| crate::dynamics::SolvedDynamics::at(m, &k, inv, &solved.state, source))
        .transpose()?;
    Ok(Solution {
        kinematics: k,
        solved,
        sensitivities,
        dynamics,
    })
}

/// A solved configuration and the kinematics (with the inputs) that solved it.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The kinematics with the inputs chosen, shared with the facade.
    pub kinematics: Arc<Kinematics>,
    /// The configuration and its motion.
    pub solved: Solved,
    /// One per asked param, in the order asked.
    pub sensitivities: Vec<screwkit_kinematics::Sensitivity>,
    /// The inverse dynamics, when asked ([`SolveRequest::dynamics`]).
    pub dynamics: Option<crate::dynamics::SolvedDynamics>,
}

impl Solution {
    /// The document of `screwkit solve --json` (with `--dynamics` when it was asked).
    pub fn document(&self) -> crate::solve::SolveDocument<'_> {
        crate::solve::SolveDocument::new(
            &self.kinematics,
            &self.solved,
            &self.sensitivities,
            self.dynamics.as_ref(),
        )
    }

    /// [`Self::document`] as a JSON value.
    pub fn to_json(&self) -> serde_json::Value {
        self.document().to_value()
    }

    /// The text `screwkit solve` prints.
    pub fn to_text(&self) -> String {
        crate::solve::solve_text(
            &self.kinematics,
            &self.solved,
            &self.sensitivities,
            self.dynamics.as_ref(),
        )
    }

    /// The position, velocity and acceleration of the named point.
    pub fn point(&self, id: &str) -> Option<&screwkit_kinematics::PointMotion> {
        let i = self
            .kinematics
            .model
            .point_ids
            .iter()
            .position(|p| p == id)?;
        self.solved.state.points.get(i)
    }
}
