//! The reference study of a mechanism: everything the generic report of a graph file shows
//! that takes a solver — the mobility at the reference with its spectrum, the kinematic model
//! and the sweep of the first input. Computed here, rendered by `screwkit-report`, which runs
//! no solver.

use crate::bodies::Bodies;
use crate::error::KinematicsError;
use crate::input_sweep::{NoSweep, Sweep, default_steps, sweep};
use crate::mobility::{DEFAULT_RANK_TOLERANCE, Mobility};
use crate::model::KinematicModel;
use crate::model::body_poses;
use crate::solve::Kinematics;
use crate::view_frames::{MAX_FRAMES, ViewFrames, ViewQuantity, pick};
use faer::Par;
use screwkit_graph::{Mechanism, Topology};

/// Settings of the reference study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOptions {
    /// Relative singular-value threshold of the rank decision.
    pub tolerance: f64,
    /// Sweep steps on each side of the reference; `None`: [`default_steps`].
    pub steps: Option<usize>,
    /// The threads of every factorisation ([`crate::SolverOptions::par`] says why one is the
    /// default).
    pub par: Par,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_RANK_TOLERANCE,
            steps: None,
            par: Par::Seq,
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
    /// The 3D view: the bars at the sweep's samples (thinned to [`crate::view_frames::MAX_FRAMES`]),
    /// or in the reference configuration alone when there is no sweep; `None` when the
    /// bodies cannot be placed or the mechanism is too large to draw.
    pub view: Option<ViewFrames>,
    /// The drive forces along the sweep, when the mechanism has mass properties (set by the
    /// caller, which knows where the masses come from: [`ReferenceStudy::with_drive`]); `Err`
    /// says why they could not be computed.
    pub drive: Option<Result<crate::DriveSweep, String>>,
}

impl ReferenceStudy {
    /// Compute the study of `m`. Only the mobility analysis failing is an error; a mechanism
    /// the solver cannot move is a study without a sweep.
    pub fn compute(m: &Mechanism, opts: &StudyOptions) -> Result<Self, KinematicsError> {
        let topology = Topology::new(m);
        // The report plots the spectrum: every singular value where the dense SVD takes it.
        let mobility = Mobility::spectrum_at_reference(m, &topology, opts.tolerance, opts.par)?;
        let kinematics = Kinematics::new(m, &topology).map(|mut k| {
            k.options.par = opts.par;
            k
        });
        let (model, sweep) = match &kinematics {
            Ok(k) => {
                let steps = opts.steps.unwrap_or_else(|| default_steps(m.freedoms()));
                (Some(k.model.clone()), sweep(m, k, steps))
            }
            Err(e) => (None, Err(NoSweep::AtReference(e.to_string()))),
        };
        let view = view(m, kinematics.as_ref(), &sweep);
        Ok(Self {
            mobility,
            model,
            sweep,
            branches: None,
            view,
            drive: None,
        })
    }

    /// The study with the drive forces along its sweep for the mass properties `mass`
    /// ([`crate::DriveSweep`]); unchanged when there is no sweep.
    pub fn with_drive(mut self, m: &Mechanism, mass: crate::dynamics::MassModel<f64>) -> Self {
        if let Ok(s) = &self.sweep {
            self.drive = Some(crate::DriveSweep::compute(m, s, mass));
        }
        self
    }
}

/// The bars at the sweep's samples (the driven input's value labels each frame: rad or m), or
/// at the reference when there is no sweep.
fn view(
    m: &Mechanism,
    k: Result<&Kinematics, &KinematicsError>,
    sweep: &Result<Sweep, NoSweep>,
) -> Option<ViewFrames> {
    let members = m
        .structure
        .as_ref()
        .map(|s| s.members.as_slice())
        .unwrap_or(&[]);
    let bodies = Bodies::new(m, members).ok()?;
    match (k, sweep) {
        (Ok(k), Ok(s)) if !s.samples.is_empty() => {
            let frames: Vec<(Vec<f64>, Vec<_>)> = pick(s.samples.len(), MAX_FRAMES)
                .into_iter()
                .map(|i| {
                    let x = &s.samples[i];
                    (vec![x.input], body_poses(&k.model, &k.geometry, &x.q))
                })
                .collect();
            let quantity = ViewQuantity {
                name: format!("{} from the reference", s.label),
                unit: if s.linear { "m" } else { "rad" }.to_string(),
            };
            ViewFrames::new(m, &bodies, Some(m.ground), vec![quantity], &frames)
        }
        _ => ViewFrames::reference(m, &bodies),
    }
}
