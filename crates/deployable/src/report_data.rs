//! Everything the TSDAM report shows, computed: the paper's equations and Table 2 under both
//! scalings, the mobility table, eq. 9's screw, the audit (the validation run of
//! `papers/tsdam/paper.toml`, whose deployment study is the deployment every figure draws), the
//! node statistics and the closed-form knee series. The report crate renders [`TsdamData`] and
//! computes nothing.

use crate::deployment::{
    Deployment, DeploymentError, DeploymentSpec, KneeSeries, adjacent_units, deploy_ring,
    knee_series, node_stats,
};
use crate::dynamics::{DeploymentDynamics, DynamicsSpec, DynamicsStudyError, deployment_dynamics};
use crate::eq9::{Eq9Check, eq9_from_unit_file};
use crate::geometry::{
    FormulaRow, GeometryError, MobilityRow, Table2Column, mobility_rows, table2_formulas,
    table2_ours,
};
use crate::measure::TsdamMeasurements;
use crate::stats::{AdjacentUnits, Frame, NodeStat};
use crate::structure_measure::{StructureStudy, structure_study};
use crate::structure_study::StructureStudyError;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What the TSDAM report computes. The default is the paper's: a ring of 12 units deployed
/// in 106 steps of 0.5 s, audited by `papers/tsdam/paper.toml`.
#[derive(Debug, Clone, PartialEq)]
pub struct TsdamOptions {
    /// Units of the deployed hub ring (at least 3; the paper's 12).
    pub ring_units: usize,
    /// Time steps of the 53 s deployment (106: every 0.5 s, so 26 s is a sample).
    pub steps: usize,
    /// The repository's `graphs/` directory (the mobility table reads its files).
    pub graphs_dir: PathBuf,
    /// The audit: `papers/tsdam/paper.toml` (the claims, the printed tables, the rule).
    pub paper: PathBuf,
    /// The deployment dynamics (its `units` follow `ring_units`).
    pub dynamics: DynamicsSpec,
}

impl TsdamOptions {
    /// The paper's defaults, reading `graphs/` and `papers/tsdam/paper.toml` under `root` (a
    /// checkout of the repository). The library never guesses where that is: the CLI finds it
    /// from the working directory, tests from their manifest.
    pub fn in_repository(root: &Path) -> Self {
        Self {
            ring_units: 12,
            steps: DeploymentSpec::default().steps,
            graphs_dir: root.join("graphs"),
            paper: root.join("papers/tsdam/paper.toml"),
            dynamics: DynamicsSpec::default(),
        }
    }
}

/// Why the TSDAM data could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum TsdamDataError {
    /// Table 2 or the mobility table.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The deployment of the ring.
    #[error("deployment: {0}")]
    Deployment(#[from] DeploymentError),
    /// The validation run of the paper file.
    #[error("the audit (papers/tsdam/paper.toml): {0}")]
    Validate(#[from] screwkit_validate::ValidateError),
    /// The drive torque and hinge forces.
    #[error("deployment dynamics: {0}")]
    Dynamics(#[from] DynamicsStudyError),
    /// The check of Eq. 9's screw.
    #[error("eq. 9: {0}")]
    Eq9(String),
    /// The frame analyses of Table 5.
    #[error("structure: {0}")]
    Structure(#[from] StructureStudyError),
}

/// Samples of the closed-form knee series (dense: the constant-rate knee speed is singular at
/// the lock).
pub const KNEE_STEPS: usize = 1060;

/// The computed reproduction.
#[derive(Debug, Clone)]
pub struct TsdamData {
    /// The unit file's mechanism (its loop equations are printed).
    pub unit: screwkit_graph::Mechanism,
    /// Table 2's columns as our mechanism gives them.
    pub table2: Vec<Table2Column>,
    /// The formulas that recover Table 2's printed numbers.
    pub formulas: Vec<FormulaRow>,
    /// `screwkit mobility` of the unit and ring files.
    pub mobility: Vec<MobilityRow>,
    /// Eq. 9's screw against the unit file's.
    pub eq9: Eq9Check,
    /// The validation run of the paper file: the audit's rows, checks and conclusions.
    pub validation: screwkit_validate::Report,
    /// The ring's deployment.
    pub deployment: Arc<Deployment>,
    /// What it was asked.
    pub spec: DeploymentSpec,
    /// Every unit's statistics, unit frame then ring frame.
    pub stats: Vec<NodeStat>,
    /// Units 1 and 2 compared in the ring frame.
    pub adjacent_ring: AdjacentUnits,
    /// The same in the unit frames.
    pub adjacent_unit: AdjacentUnits,
    /// The knees under the deployment's profile and under a constant rate, densely sampled.
    pub knee_profile: KneeSeries,
    /// The same at a constant rate.
    pub knee_constant: KneeSeries,
    /// Drive torque, energy and hinge forces over three strokes, space and 1 g (ours: the
    /// paper gives no dynamics).
    pub dynamics: DeploymentDynamics,
    /// The latched ring as a frame (ours: Tables 4–5's question), the audit's `fea` study.
    pub structure: Arc<StructureStudy>,
    /// The 3D view: the ring's bars at the deployment's samples, in the ring frame.
    pub view: Option<screwkit_kinematics::view_frames::ViewFrames>,
}

/// Compute the reproduction, one `progress` line per stage.
pub fn compute(
    opts: &TsdamOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<TsdamData, TsdamDataError> {
    progress("geometry: Table 2 (closed form)");
    let table2 = table2_ours()?;
    let formulas = table2_formulas();

    progress("mobility: unit and hub rings of 12, 18, 24 units, at 25°, stowed and at the lock");
    let mobility = mobility_rows(&opts.graphs_dir)?;
    let eq9 = eq9_from_unit_file().map_err(TsdamDataError::Eq9)?;
    let unit =
        crate::deployment::load_graph("tsdam-unit.toml", crate::deployment::UNIT_GRAPH, &[])?;

    let mut measurements = TsdamMeasurements::new();
    let d0 = DeploymentSpec::default();
    measurements.deployment.overrides = (
        (opts.ring_units != 12).then_some(opts.ring_units),
        (opts.steps != d0.steps).then_some(opts.steps),
    );
    progress(&format!(
        "audit: {} — mobility studies, the closed form, and the deployment of a ring of {} units, {} samples over {} s ({} profile)",
        opts.paper.display(),
        opts.ring_units,
        opts.steps + 1,
        d0.duration,
        d0.profile
    ));
    let outcome = screwkit_validate::validate_with(&opts.paper, &measurements.list())?;
    let (deployment, spec) = match (
        measurements.deployment.deployment(),
        measurements.deployment.spec(),
    ) {
        (Some(d), Some(s)) => (d, s),
        // A paper file without the deployment study: deploy here with the options given.
        _ => {
            let spec = DeploymentSpec {
                steps: opts.steps,
                ..DeploymentSpec::default()
            };
            (Arc::new(deploy_ring(opts.ring_units, &spec)?), spec)
        }
    };

    // The structural study the audit judged; a paper file without it: computed here.
    let structure = match measurements.structure.study() {
        Some(s) => s,
        None => Arc::new(structure_study(progress)?),
    };
    progress("statistics (unit and ring frames) and the knees in closed form");
    let all_units: Vec<usize> = (1..=deployment.units).collect();
    let mut stats = node_stats(&deployment, Frame::Unit, &all_units);
    stats.extend(node_stats(&deployment, Frame::Ring, &all_units));
    let dense = |profile: &str| DeploymentSpec {
        steps: KNEE_STEPS,
        profile: profile.to_string(),
        ..spec.clone()
    };
    let dyn_spec = DynamicsSpec {
        units: opts.ring_units,
        ..opts.dynamics.clone()
    };
    progress(&format!(
        "dynamics: drive torque and hinge forces of the {}-unit ring with tube masses, {} s strokes, space and 1 g",
        dyn_spec.units,
        dyn_spec
            .strokes
            .iter()
            .map(|t| t.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let dynamics = deployment_dynamics(&dyn_spec)?;
    let view = crate::view::deployment_view(&deployment)?;
    Ok(TsdamData {
        view,
        dynamics,
        structure,
        adjacent_ring: adjacent_units(&deployment, Frame::Ring),
        adjacent_unit: adjacent_units(&deployment, Frame::Unit),
        knee_profile: knee_series(&dense(&spec.profile))?,
        knee_constant: knee_series(&dense("constant"))?,
        unit,
        table2,
        formulas,
        mobility,
        eq9,
        validation: outcome.report,
        deployment,
        spec,
        stats,
    })
}
