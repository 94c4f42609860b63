//! The reference study of a mechanism: everything the generic report of a graph file shows
//! that takes a solver — the mobility at the reference with its spectrum, the kinematic model
//! and the sweep of the first input. Computed here, rendered by `screwkit-report`, which runs
//! no solver.

use crate::error::KinematicsError;
use crate::input_sweep::{NoSweep, Sweep, default_steps, sweep};
use crate::mobility::{DEFAULT_RANK_TOLERANCE, Mobility};
use crate::model::KinematicModel;
use crate::solve::Kinematics;
use screwkit_graph::{Mechanism, Topology};

/// Settings of the reference study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOptions {
    /// Relative singular-value threshold of the rank decision.
    pub tolerance: f64,
    /// Sweep steps on each side of the reference; `None`: [`default_steps`].
    pub steps: Option<usize>,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_RANK_TOLERANCE,
            steps: None,
        }
    }
}

/// What a mechanism's generic report shows that a solver computed.
#[derive(Debug, Clone)]
pub struct ReferenceStudy {
    /// The mobility at the reference configuration.
    pub mobility: Mobility,
    /// The kinematic model (freedom labels, points, length scale), when the mechanism has one.
    pub model: Option<KinematicModel>,
    /// The sweep of the first input, or why there is none.
    pub sweep: Result<Sweep, NoSweep>,
    /// The motion branches over the file's module count, when it has one (set by the caller
    /// with the file's text: [`crate::BranchStudy::compute`]).
    pub branches: Option<crate::BranchStudy>,
}

impl ReferenceStudy {
    /// Compute the study of `m`. Only the mobility analysis failing is an error; a mechanism
    /// the solver cannot move is a study without a sweep.
    pub fn compute(m: &Mechanism, opts: &StudyOptions) -> Result<Self, KinematicsError> {
        let topology = Topology::new(m);
        let mobility = Mobility::at_reference(m, &topology, opts.tolerance)?;
        let (model, sweep) = match Kinematics::new(m, &topology) {
            Ok(k) => {
                let steps = opts.steps.unwrap_or_else(|| default_steps(m.freedoms()));
                (Some(k.model.clone()), sweep(m, &k, steps))
            }
            Err(e) => (None, Err(NoSweep::AtReference(e.to_string()))),
        };
        Ok(Self {
            mobility,
            model,
            sweep,
            branches: None,
        })
    }
}
