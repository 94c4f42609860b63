//! The solver facade: a mechanism with its inputs, driven to input values and rates.

use crate::engine::{self, Converged, SparseStop};
use crate::error::{Failure, KinematicsError};
use crate::model::{Geometry, KinematicModel, body_poses, world_screws};
use crate::motion::{MotionState, VelocityInfo, VelocityProblem, lie_bias, motion_from, motion_of};
use crate::position::{
    Conditioning, Configuration, Corrector, SolverOptions, Stopped, continue_to, follow,
    passive_conditioning,
};
use crate::sparse::{SparseFailure, SparseStructure};
use faer::Par;
use screwkit_graph::{FreedomId, Mechanism, Topology};
use std::sync::{Arc, Mutex};

/// Which linear algebra the facade solves with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Engine {
    /// Sparse above [`SPARSE_FROM_FREEDOMS`] freedoms, dense below; the dense solver takes over
    /// wherever the sparse one cannot answer (dependent columns, idle freedoms) and fits.
    Auto,
    /// Truncated-SVD least squares on dense matrices: the reference, with full diagnostics.
    Dense,
    /// The sparse normal-equations solver (`crate::sparse`), falling back as `Auto` does.
    Sparse,
}

/// Above this many freedoms `Engine::Auto` solves sparse: below it a dense SVD takes
/// microseconds and gives the complete singular-value picture.
pub const SPARSE_FROM_FREEDOMS: usize = 64;

/// The sparse structure and the inputs and parallelism it was built for.
type StructureCache = Arc<
    Mutex<
        Option<(
            Vec<FreedomId>,
            Par,
            Arc<Result<SparseStructure, SparseFailure>>,
        )>,
    >,
>;

/// A mechanism ready to be solved: model, geometry at the file's params, and the input freedoms.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// Freedoms, loops, tree and points.
    pub model: KinematicModel,
    /// The geometry at the file's params.
    pub geometry: Geometry<f64>,
    /// Input freedoms, in order.
    pub inputs: Vec<FreedomId>,
    /// Tolerances and step sizes of the position solver.
    pub options: SolverOptions,
    /// Which solver (dense, sparse or by size).
    pub engine: Engine,
    /// The motion branch (numbered from 1 as `mobility` lists them) along which a solve leaves
    /// the reference configuration when it is singular; `None`: the one the inputs single out
    /// (`crate::branch`).
    pub branch: Option<usize>,
    /// The sparse structure for the inputs it was built for (symbolic analysis is reused
    /// across every solve with the same inputs).
    structure: StructureCache,
}

impl Kinematics {
    /// The mechanism with the file's `[input]` joints (every freedom of each) as inputs.
    pub fn new(m: &Mechanism, topology: &Topology) -> Result<Self, KinematicsError> {
        let model = KinematicModel::new(m, topology)?;
        let geometry = Geometry::new(m, &m.param_values_f64())?;
        let inputs = m
            .inputs
            .iter()
            .flat_map(|&j| model.joint_freedoms(j))
            .map(FreedomId::new)
            .collect();
        Ok(Self {
            model,
            geometry,
            inputs,
            options: SolverOptions::default(),
            engine: Engine::Auto,
            branch: None,
            structure: StructureCache::default(),
        })
    }

    /// Replace the inputs by freedoms named by label (`O2`, `S.2`).
    pub fn set_inputs(&mut self, labels: &[String]) -> Result<(), KinematicsError> {
        let mut inputs = Vec::with_capacity(labels.len());
        for l in labels {
            let f = self.freedom(l)?;
            if inputs.contains(&f) {
                return Err(KinematicsError::BadInput(format!(
                    "input `{l}` is given twice"
                )));
            }
            inputs.push(f);
        }
        self.inputs = inputs;
        Ok(())
    }

    /// A freedom by label, with a helpful error.
    pub fn freedom(&self, label: &str) -> Result<FreedomId, KinematicsError> {
        self.model.freedom_index(label).ok_or_else(|| {
            let known: Vec<&str> = self.model.freedoms.iter().take(12).map(|f| f.label.as_str()).collect();
            KinematicsError::BadInput(format!(
                "`{label}` is not a joint freedom of `{}` (freedoms: {}{}; multi-freedom joints are `ID.1`, `ID.2`, …)",
                self.model.name,
                known.join(", "),
                if self.model.freedoms.len() > 12 { ", …" } else { "" }
            ))
        })
    }

    /// The reference configuration (every joint value 0).
    pub fn reference(&self) -> Vec<f64> {
        vec![0.0; self.model.freedom_count()]
    }

    /// Whether the dense solver's matrices fit the size limit.
    pub fn dense_fits(&self) -> bool {
        crate::constraint::check_dense_model(&self.model).is_ok()
    }

    pub(crate) fn wants_sparse(&self) -> bool {
        match self.engine {
            Engine::Dense => false,
            Engine::Sparse => true,
            Engine::Auto => self.model.freedom_count() > SPARSE_FROM_FREEDOMS || !self.dense_fits(),
        }
    }

    /// The sparse structure for the current inputs and [`SolverOptions::par`] (built once,
    /// then shared).
    pub fn sparse_structure(&self) -> Arc<Result<SparseStructure, SparseFailure>> {
        let mut cache = self.structure.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((inputs, par, s)) = cache.as_ref()
            && *inputs == self.inputs
            && *par == self.options.par
        {
            return s.clone();
        }
        let passive: Vec<usize> = (0..self.model.freedom_count())
            .filter(|&f| !self.inputs.contains(&FreedomId::new(f)))
            .collect();
        let par = self.options.par;
        let s = Arc::new(SparseStructure::new(&self.model, &passive).map(|st| st.with_par(par)));
        *cache = Some((self.inputs.clone(), par, s.clone()));
        s
    }

    /// Where the inputs stand in `q`, for messages.
    fn at(&self, q: &[f64]) -> String {
        self.inputs
            .iter()
            .map(|&f| format!("{} = {:.6}", self.model.freedoms[f].label, q[f]))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The error for a sparse stop when the dense solver cannot be asked.
    fn sparse_error(&self, q: &[f64], stop: SparseStop) -> KinematicsError {
        let failure = match stop {
            SparseStop::Position(f) => f,
            SparseStop::Sparse(e) => Failure::Degenerate {
                detail: e.to_string(),
            },
        };
        KinematicsError::Solve {
            at: self.at(q),
            failure,
        }
    }

    /// Drive the inputs from configuration `from` to `targets` along the branch.
    pub fn position(
        &self,
        from: &[f64],
        targets: &[f64],
    ) -> Result<Configuration, KinematicsError> {
        self.position_with(from, targets, |_| Ok(()))
    }

    /// Position, then velocity and acceleration at the reached configuration: on the sparse
    /// path the last Newton factorisation serves both rate solves.
    pub fn position_and_motion(
        &self,
        from: &[f64],
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<(Configuration, MotionState), KinematicsError> {
        let mut state = None;
        let config = self.position_with(from, targets, |c| {
            state = Some(self.sparse_motion(c, rates, accels));
            Ok(())
        })?;
        match state {
            Some(Ok(s)) => Ok((config, s)),
            // The dense solver names what the sparse one could not solve, where it fits.
            Some(Err(e)) if !self.dense_fits() => Err(e),
            _ => {
                let s = self.motion_dense(&config.q, rates, accels)?;
                Ok((config, s))
            }
        }
    }

    /// The path from `from` to `targets`; from a singular reference configuration its first
    /// step is along a motion branch ([`crate::branch`]).
    fn position_with(
        &self,
        from: &[f64],
        targets: &[f64],
        at_end: impl FnMut(&Converged<'_>) -> Result<(), KinematicsError>,
    ) -> Result<Configuration, KinematicsError> {
        let delta: Vec<f64> = (self.inputs.iter().zip(targets))
            .map(|(&f, t)| t - from.get(f.index()).copied().unwrap_or(0.0))
            .collect();
        if from.len() == self.model.freedom_count()
            && let Some(d) = self.departure(from, &delta)?
        {
            let start = self.leave_along(from, targets, &d)?;
            let mut c = self.follow_path(&start, targets, at_end)?;
            c.steps += 1;
            return Ok(c);
        }
        self.follow_path(from, targets, at_end)
    }

    /// The path on the sparse solver when it applies, else (or when it cannot answer and the
    /// dense one fits) on the dense one; `at_end` sees the sparse end state.
    fn follow_path(
        &self,
        from: &[f64],
        targets: &[f64],
        mut at_end: impl FnMut(&Converged<'_>) -> Result<(), KinematicsError>,
    ) -> Result<Configuration, KinematicsError> {
        if self.wants_sparse() {
            let structure = self.sparse_structure();
            match structure.as_ref() {
                Ok(st) => match self.follow_sparse(st, from, targets) {
                    Ok((config, end)) => {
                        at_end(&end)?;
                        return Ok(config);
                    }
                    Err((q, stop)) if !self.dense_fits() => return Err(self.sparse_error(&q, stop)),
                    Err(_) => {}
                },
                Err(e) if !self.dense_fits() => {
                    return Err(self.sparse_error(from, SparseStop::Sparse(e.clone())));
                }
                Err(_) => {}
            }
        }
        continue_to(
            &self.model,
            &self.geometry,
            from,
            &self.inputs,
            targets,
            &self.options,
        )
    }

    fn follow_sparse<'s>(
        &self,
        structure: &'s SparseStructure,
        from: &[f64],
        targets: &[f64],
    ) -> Result<(Configuration, Converged<'s>), (Vec<f64>, SparseStop)> {
        let mut delta = vec![0.0; self.model.freedom_count()];
        for (k, &f) in self.inputs.iter().enumerate() {
            delta[f] = targets[k] - from[f];
        }
        let mut c = SparseCorrector {
            structure,
            kin: self,
            delta,
            last: None,
        };
        match follow(&mut c, from, &self.inputs, targets, &self.options) {
            Ok((q, iterations, steps)) => {
                let end = match c.last.take() {
                    Some(end) if end.q == q => end,
                    _ => engine::newton(
                        structure,
                        &self.model,
                        &self.geometry,
                        q.clone(),
                        &self.options,
                    )?,
                };
                // An end state at q itself has the loops evaluated there: its raw residual
                // is `residual_norm(q)`, from the same products.
                let residual = if end.q == q {
                    end.state.raw_norm
                } else {
                    crate::closure::residual_norm(&self.model, &self.geometry, &q)
                };
                Ok((
                    Configuration {
                        q,
                        residual,
                        iterations,
                        steps,
                        sparse: true,
                        conditioning: None,
                    },
                    end,
                ))
            }
            Err(Stopped::Start(q, stop)) => Err((q, stop)),
            Err(Stopped::Tangent(e)) => Err((from.to_vec(), SparseStop::Sparse(e))),
            Err(Stopped::Step(q, stop)) => {
                Err((q, stop.unwrap_or(SparseStop::Position(Failure::BranchJump))))
            }
        }
    }

    /// Rates and accelerations on the sparse solver at a converged end state.
    pub(crate) fn sparse_motion(
        &self,
        end: &Converged<'_>,
        rates: &[f64],
        accels: &[f64],
    ) -> Result<MotionState, KinematicsError> {
        let st = end.factor.structure();
        let known = |values: &[f64]| {
            let mut v = vec![0.0; self.model.freedom_count()];
            for (k, &f) in self.inputs.iter().enumerate() {
                v[f] = values[k];
            }
            v
        };
        let degenerate = |e: SparseFailure, what: &str| match e {
            SparseFailure::Inconsistent { residual } => KinematicsError::InconsistentInputs {
                what: what.to_string(),
                residual,
            },
            other => KinematicsError::Solve {
                at: self.at(&end.q),
                failure: Failure::Degenerate {
                    detail: other.to_string(),
                },
            },
        };
        let mut qd = engine::velocity(st, &end.factor, &known(rates))
            .map_err(|e| degenerate(e, "the input rates"))?;
        if end.chord {
            engine::refine(st, &end.factor, &self.model, &end.state, None, &mut qd);
        }
        let mut qdd = engine::acceleration(
            st,
            &end.factor,
            &self.model,
            &end.state,
            &qd,
            &known(accels),
        )
        .map_err(|e| degenerate(e, "the input accelerations"))?;
        if end.chord {
            let minus_bias: Vec<[f64; 6]> = engine::local_bias(&self.model, &end.state.local, &qd)
                .iter()
                .map(|b| b.map(|x| -x))
                .collect();
            engine::refine(
                st,
                &end.factor,
                &self.model,
                &end.state,
                Some(&minus_bias),
                &mut qdd,
            );
        }
        Ok(self.bodies_and_points(&end.q, &qd, &qdd))
    }

    /// The motion state of every body and point from the joint motion (a sparse solve's: no
    /// free passive or idle freedoms).
    pub(crate) fn bodies_and_points(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> MotionState {
        let poses = body_poses(&self.model, &self.geometry, q);
        let screws = world_screws(&self.model, &self.geometry, &poses, q);
        motion_from(
            &self.model,
            &self.geometry,
            &poses,
            &screws,
            q,
            qd,
            qdd,
            VelocityInfo {
                free_passive: 0,
                idle: 0,
            },
        )
    }

    /// The conditioning of the passive freedoms at an assembled configuration `q` by a dense
    /// SVD, for a solve that did not compute it (the sparse one); `TooLarge` beyond the dense
    /// limit.
    pub fn passive_conditioning(&self, q: &[f64]) -> Result<Conditioning, KinematicsError> {
        crate::constraint::check_dense_model(&self.model)?;
        passive_conditioning(
            &self.model,
            &self.geometry,
            q,
            &self.inputs,
            self.options.par,
        )
    }

    /// Velocities and accelerations at an assembled configuration `q` (Lie-bracket method).
    pub fn motion(
        &self,
        q: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<MotionState, KinematicsError> {
        if self.wants_sparse()
            && let Ok(st) = self.sparse_structure().as_ref()
        {
            let state = engine::evaluate(&self.model, &self.geometry, q);
            match st.factor(&state.columns) {
                Ok(factor) => {
                    let end = Converged {
                        q: q.to_vec(),
                        iterations: 0,
                        state,
                        factor,
                        chord: false,
                    };
                    match self.sparse_motion(&end, rates, accels) {
                        Ok(s) => return Ok(s),
                        Err(e) if !self.dense_fits() => return Err(e),
                        Err(_) => {}
                    }
                }
                Err(e) if !self.dense_fits() => {
                    return Err(self.sparse_error(q, SparseStop::Sparse(e)));
                }
                Err(_) => {}
            }
        }
        self.motion_dense(q, rates, accels)
    }

    /// The joint rates of a unit rate of each input in turn, the other inputs held, at an
    /// assembled configuration `q` (in the order of [`Kinematics::inputs`]): the basis of the
    /// velocity space that inverse dynamics pairs the bodies' wrenches with. One factorisation
    /// serves every input, sparse or dense as in [`Kinematics::motion`].
    pub fn velocity_basis(&self, q: &[f64]) -> Result<Vec<Vec<f64>>, KinematicsError> {
        let n = self.model.freedom_count();
        if self.wants_sparse()
            && let Ok(st) = self.sparse_structure().as_ref()
        {
            let state = engine::evaluate(&self.model, &self.geometry, q);
            match st.factor(&state.columns) {
                Ok(factor) => {
                    let solved: Result<Vec<Vec<f64>>, SparseFailure> = (self.inputs.iter())
                        .map(|&f| {
                            let mut known = vec![0.0; n];
                            known[f] = 1.0;
                            engine::velocity(st, &factor, &known)
                        })
                        .collect();
                    match solved {
                        Ok(basis) => return Ok(basis),
                        Err(e) if !self.dense_fits() => {
                            return Err(self.sparse_error(q, SparseStop::Sparse(e)));
                        }
                        Err(_) => {}
                    }
                }
                Err(e) if !self.dense_fits() => {
                    return Err(self.sparse_error(q, SparseStop::Sparse(e)));
                }
                Err(_) => {}
            }
        }
        let (problem, _) = self.dense_problem(q)?;
        (0..self.inputs.len())
            .map(|i| {
                let unit: Vec<f64> = (0..self.inputs.len())
                    .map(|k| if k == i { 1.0 } else { 0.0 })
                    .collect();
                problem.velocity(&unit)
            })
            .collect()
    }

    /// The dense velocity problem at `q`, refused when the inputs leave passive freedoms free
    /// (idle ones excepted).
    fn dense_problem(&self, q: &[f64]) -> Result<(VelocityProblem, VelocityInfo), KinematicsError> {
        crate::constraint::check_dense_model(&self.model)?;
        let problem = VelocityProblem::new(
            &self.model,
            &self.geometry,
            q,
            &self.inputs,
            self.options.par,
        )?;
        let info = problem.info(&self.model);
        if info.free_passive > info.idle {
            return Err(KinematicsError::Underactuated {
                free: info.free_passive - info.idle,
                inputs: self.inputs.len(),
                idle: info.idle,
            });
        }
        Ok((problem, info))
    }

    /// Velocities and accelerations on the dense solver.
    pub fn motion_dense(
        &self,
        q: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<MotionState, KinematicsError> {
        let (problem, info) = self.dense_problem(q)?;
        let qd = problem.velocity(rates)?;
        let bias = lie_bias(&self.model, &problem.screws, &qd);
        let qdd = problem.acceleration(accels, &bias)?;
        Ok(motion_of(
            &self.model,
            &self.geometry,
            &problem,
            q,
            &qd,
            &qdd,
            info,
        ))
    }
}

/// The sparse corrector: Newton on the sparse system, tangents from its last factorisation.
struct SparseCorrector<'s, 'k> {
    structure: &'s SparseStructure,
    kin: &'k Kinematics,
    /// Input increments at the input freedoms, zero elsewhere.
    delta: Vec<f64>,
    last: Option<Converged<'s>>,
}

impl<'s> Corrector for SparseCorrector<'s, '_> {
    type Fail = SparseStop;
    type TangentError = SparseFailure;
    fn correct(&mut self, q: Vec<f64>) -> Result<(Vec<f64>, usize), (Vec<f64>, SparseStop)> {
        let k = self.kin;
        let c = engine::newton(self.structure, &k.model, &k.geometry, q, &k.options)?;
        let out = (c.q.clone(), c.iterations);
        self.last = Some(c);
        Ok(out)
    }
    fn tangent(&mut self, q: &[f64]) -> Result<Vec<f64>, SparseFailure> {
        match &self.last {
            Some(c) if c.q == q => engine::velocity(self.structure, &c.factor, &self.delta),
            _ => {
                let k = self.kin;
                let state = engine::evaluate(&k.model, &k.geometry, q);
                let factor = self.structure.factor(&state.columns)?;
                engine::velocity(self.structure, &factor, &self.delta)
            }
        }
    }
}
