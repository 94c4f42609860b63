//! Leaving a singular configuration along one of its motion branches.
//!
//! At a bifurcation (a four-bar at its change point, A02 laid flat) the passive joints' Jacobian
//! loses rank and the input rates no longer fix the motion to first order: the predictor of path
//! following has no direction. The branches through the configuration are those of the
//! finite-mobility analysis ([`crate::singular`]), numbered as `mobility` lists them. A solve
//! that starts there leaves along one of them:
//!
//! - the branch chosen by number ([`Kinematics::branch`], `--branch K`), or
//! - the only branch along which the inputs can move as asked (A02 flat driven by crank 0: only
//!   the parallelogram motion turns it), or
//! - none: a named error ([`BranchError::Ambiguous`]) when several branches move the inputs
//!   alike (a four-bar at its change point driven by its crank: both assemblies turn it).
//!
//! The direction on branch K is the combination d of its confirmed tangents whose input
//! components are the asked input increments (least squares; a branch that does not move the
//! inputs that way is refused). The first step is q + s·d with the inputs set, corrected by
//! Newton with the inputs held, and accepted when the correction is small against the step and
//! the rates there point along d rather than along any other candidate branch; the step is halved
//! until it is. From there the ordinary path following takes over. Only the reference
//! configuration (where `mobility` numbers the branches) is analysed, on the dense solver, and
//! above 64 freedoms only when a branch is asked for.
//!
//! A branch along which the rank stays deficient (A02's branches on which the first cells stay
//! flat) cannot be followed: the rate equations along it never fix the motion, so the solver's
//! predictor has no direction anywhere on it ([`BranchError::RankDeficient`]).

use crate::error::KinematicsError;
use crate::lsq::LeastSquares;
use crate::motion::VelocityProblem;
use crate::position::{dist, newton};
use crate::singular::FiniteMobility;
use crate::solve::Kinematics;
use faer::Mat;
use screwkit_graph::FreedomId;

/// Why a branch could not be chosen or left along.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BranchError {
    #[error(
        "branch {given} does not exist: the reference configuration has {count} motion branch{} (numbered 1 … {count} as `screwkit mobility` lists them)",
        if *count == 1 { "" } else { "es" }
    )]
    /// No branch of that number.
    OutOfRange {
        /// The number asked for.
        given: usize,
        /// Branches at the configuration.
        count: usize,
    },
    #[error(
        "branch {given} was asked for, but the reference configuration is regular: one motion passes through it and there is no branch to choose (drop the branch choice)"
    )]
    /// A branch was asked for at a regular configuration.
    Regular {
        /// The number asked for.
        given: usize,
    },
    #[error(
        "the inputs cannot tell the motion branches apart at this singular configuration: branches {} {} move {inputs} as asked; choose one by number (`--branch K`, numbered as `screwkit mobility` lists them)",
        list(branches),
        if branches.len() == 2 { "both" } else { "all" }
    )]
    /// The inputs move as asked along more than one branch.
    Ambiguous {
        /// Those branches (numbered from 1).
        branches: Vec<usize>,
        /// The inputs, as named.
        inputs: String,
    },
    #[error(
        "branch {branch} does not move {inputs} as asked (along it {inputs} {what}); drive a joint that turns along it: {turning}"
    )]
    /// The chosen branch does not move the inputs as asked.
    NotAlong {
        /// The branch (from 1).
        branch: usize,
        /// The inputs, as named.
        inputs: String,
        /// What they do along it.
        what: String,
        /// The joints that turn along it.
        turning: String,
    },
    #[error(
        "no motion branch through this singular configuration moves {inputs}: it is locked for these inputs (see `screwkit mobility`)"
    )]
    /// No branch moves the inputs: the configuration is locked for them.
    NoBranch {
        /// The inputs, as named.
        inputs: String,
    },
    #[error(
        "branch {branch} keeps the rank deficient along its whole length (first-order mobility {first_order} next to it, real motion {dimension}): the rate equations along it never fix the motion, so the solver cannot follow it"
    )]
    /// The branch stays rank-deficient, so the rate equations never fix the motion along it.
    RankDeficient {
        /// The branch (from 1).
        branch: usize,
        /// The first-order mobility next to the configuration.
        first_order: usize,
        /// The branch's real dimension.
        dimension: usize,
    },
    #[error(
        "could not leave the singular configuration along branch {branch}: no step down to {smallest:.1e} of the travel landed on it ({why})"
    )]
    /// No step off the singular configuration landed on the branch.
    Departure {
        /// The branch (from 1).
        branch: usize,
        /// The smallest step tried, as a fraction of the travel.
        smallest: f64,
        /// Why the last step failed.
        why: String,
    },
}

impl BranchError {
    /// Whether the error is about what was asked for (the branch, the inputs) rather than a
    /// computation that failed.
    pub fn is_input_error(&self) -> bool {
        !matches!(self, BranchError::Departure { .. })
    }
}

fn list(b: &[usize]) -> String {
    match b {
        [] => String::new(),
        [one] => one.to_string(),
        [init @ .., last] => format!(
            "{} and {last}",
            init.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A branch and the direction along it that moves the inputs by the asked increments.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchDirection {
    /// Its number, from 1, as `mobility` lists it.
    pub branch: usize,
    /// Joint rates per unit of travel: the input components are the input increments.
    pub rates: Vec<f64>,
}

/// The way out of a singular configuration: the chosen branch's direction and those of the
/// other branches that could move the inputs alike (which the first step must not land on).
#[derive(Debug, Clone, PartialEq)]
pub struct Departure {
    /// The chosen branch and its direction.
    pub direction: BranchDirection,
    /// The other branches' rate directions that move the inputs alike.
    pub others: Vec<Vec<f64>>,
}

/// Below this relative residual the branch's tangents reproduce the asked input increments.
const FIT_TOLERANCE: f64 = 1e-3;
/// An input component of a unit tangent below this does not move (tangents are found to ~1e-6).
const STILL: f64 = 1e-4;

impl Kinematics {
    /// The branch to leave the configuration `q` along so that the inputs move by `delta` (one
    /// increment per input), when `q` is the reference and singular for these inputs; `None`
    /// where no choice is needed (a regular configuration, one that the inputs determine, a
    /// configuration other than the reference, or a mechanism beyond the dense solver).
    pub fn departure(
        &self,
        q: &[f64],
        delta: &[f64],
    ) -> Result<Option<Departure>, KinematicsError> {
        // Mechanisms the sparse solver takes (above 64 freedoms) are not checked unless a branch
        // is asked for: the check is a dense SVD, which their solves otherwise never pay.
        if q.iter().any(|&x| x != 0.0)
            || !self.dense_fits()
            || (self.branch.is_none() && self.model.freedom_count() > crate::SPARSE_FROM_FREEDOMS)
        {
            return Ok(None);
        }
        if self.branch.is_none() {
            // The common case costs one SVD: inputs that fix the motion here need no branch.
            let p = VelocityProblem::new(
                &self.model,
                &self.geometry,
                q,
                &self.inputs,
                self.options.par,
            )?;
            let info = p.info(&self.model);
            if info.free_passive <= info.idle {
                return Ok(None);
            }
        }
        let fm = self.finite_mobility(q)?;
        if !fm.singular {
            return match self.branch {
                Some(given) => Err(BranchError::Regular { given }.into()),
                None => Ok(None),
            };
        }
        // Nothing to leave along (a locked point): the solver names the singular configuration.
        if delta.iter().all(|&d| d == 0.0) || (fm.branch_list.is_empty() && self.branch.is_none()) {
            return Ok(None);
        }
        let direction = self.choose_branch(&fm, delta)?;
        let others = (fm.branch_list.iter().enumerate())
            .filter(|(i, _)| i + 1 != direction.branch)
            .filter_map(|(_, b)| self.fit(&b.tangents, delta).ok())
            .collect();
        Ok(Some(Departure { direction, others }))
    }

    /// The branch of `fm` along which the inputs can move by `delta`: [`Kinematics::branch`]
    /// when set, else the only one that can.
    pub fn choose_branch(
        &self,
        fm: &FiniteMobility,
        delta: &[f64],
    ) -> Result<BranchDirection, KinematicsError> {
        let inputs = self.input_labels();
        let fits: Vec<Result<Vec<f64>, String>> = fm
            .branch_list
            .iter()
            .map(|b| self.fit(&b.tangents, delta))
            .collect();
        let number = match self.branch {
            Some(given) => {
                if given == 0 || given > fm.branch_list.len() {
                    return Err(BranchError::OutOfRange {
                        given,
                        count: fm.branch_list.len(),
                    }
                    .into());
                }
                given
            }
            None => {
                let ok: Vec<usize> = (1..=fits.len()).filter(|&i| fits[i - 1].is_ok()).collect();
                match ok.as_slice() {
                    [] => return Err(BranchError::NoBranch { inputs }.into()),
                    [one] => *one,
                    many => {
                        return Err(BranchError::Ambiguous {
                            branches: many.to_vec(),
                            inputs,
                        }
                        .into());
                    }
                }
            }
        };
        let b = &fm.branch_list[number - 1];
        let rates = match &fits[number - 1] {
            Ok(r) => r.clone(),
            Err(what) => {
                let turning: Vec<String> = (b.tangents[0].components.iter())
                    .filter(|(_, x)| x.abs() > STILL)
                    .map(|(l, _)| l.clone())
                    .collect();
                return Err(BranchError::NotAlong {
                    branch: number,
                    inputs,
                    what: what.clone(),
                    turning: turning.join(", "),
                }
                .into());
            }
        };
        if b.rank_deficient {
            return Err(BranchError::RankDeficient {
                branch: number,
                first_order: b.first_order_nearby,
                dimension: b.dimension,
            }
            .into());
        }
        Ok(BranchDirection {
            branch: number,
            rates,
        })
    }

    fn input_labels(&self) -> String {
        let l: Vec<&str> = (self.inputs.iter())
            .map(|&f| self.model.freedoms[f].label.as_str())
            .collect();
        l.join(", ")
    }

    /// The combination of `tangents` whose input components are `delta`, or what the inputs do
    /// along them instead.
    fn fit(
        &self,
        tangents: &[crate::singular::Tangent],
        delta: &[f64],
    ) -> Result<Vec<f64>, String> {
        let t: Vec<Vec<f64>> = tangents.iter().map(|t| t.values()).collect();
        let a = Mat::from_fn(self.inputs.len(), t.len(), |i, c| t[c][self.inputs[i]]);
        let moves = (0..a.nrows()).any(|i| (0..a.ncols()).any(|c| a[(i, c)].abs() > STILL));
        if !moves {
            return Err("stays still".to_string());
        }
        let c = LeastSquares::new(&a, 1e-9, self.options.par)
            .map_err(|e| e.to_string())?
            .solve(delta);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let fitted: Vec<f64> = (0..a.nrows())
            .map(|i| (0..a.ncols()).map(|k| a[(i, k)] * c[k]).sum::<f64>() - delta[i])
            .collect();
        if norm(&fitted) > FIT_TOLERANCE * norm(delta) {
            return Err("moves in other proportions".to_string());
        }
        let mut rates = vec![0.0; self.model.freedom_count()];
        for (ck, tk) in c.iter().zip(&t) {
            for (r, x) in rates.iter_mut().zip(tk) {
                *r += ck * x;
            }
        }
        Ok(rates)
    }

    /// The first step from the singular configuration `q` along a departure, towards input
    /// `targets`: a configuration on the branch, away from the singularity, from which ordinary
    /// path following continues.
    pub fn leave_along(
        &self,
        q: &[f64],
        targets: &[f64],
        departure: &Departure,
    ) -> Result<Vec<f64>, KinematicsError> {
        let (dir, others) = (&departure.direction, &departure.others);
        let delta: Vec<f64> = (self.inputs.iter().zip(targets))
            .map(|(&f, t)| t - q[f])
            .collect();
        let span = delta.iter().fold(0.0f64, |a, d| a.max(d.abs()));
        let passive: Vec<usize> = (0..q.len())
            .filter(|&f| !self.inputs.contains(&FreedomId::new(f)))
            .collect();
        let mut s = (self.options.max_step / span).min(1.0);
        let smallest = self.options.min_step / span;
        let mut why = String::new();
        while s >= smallest {
            let mut pred: Vec<f64> = q.iter().zip(&dir.rates).map(|(a, d)| a + s * d).collect();
            for (k, &f) in self.inputs.iter().enumerate() {
                pred[f] = q[f] + s * delta[k];
            }
            match newton(
                &self.model,
                &self.geometry,
                pred.clone(),
                &passive,
                &self.options,
            ) {
                Err((_, f)) => why = f.to_string(),
                Ok((q1, _)) => {
                    let moved = dist(&pred, q);
                    let correction = dist(&q1, &pred);
                    if correction > 0.25 * moved {
                        why = format!(
                            "the corrector moved {:.2} step lengths from the prediction",
                            correction / moved
                        );
                    } else {
                        match self.rates_point_along(&q1, &delta, &dir.rates, others) {
                            Ok(()) => return Ok(q1),
                            Err(e) => why = e,
                        }
                    }
                }
            }
            s *= 0.5;
        }
        Err(BranchError::Departure {
            branch: dir.branch,
            smallest,
            why,
        }
        .into())
    }

    /// The motion state at the singular configuration `q` of a motion that starts there at rest
    /// along `dir`: the joint rates are zero and the accelerations are `dir.rates` times the
    /// input accelerations over the input increments (q̈ = q′(θ) θ̈ + q″(θ) θ̇², and θ̇ = 0). A
    /// start with a nonzero input rate would need the branch's curvature q″ there, which the
    /// second-order analysis does not give: refused.
    pub fn state_at_rest(
        &self,
        q: &[f64],
        dir: &BranchDirection,
        delta: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<crate::motion::MotionState, KinematicsError> {
        if rates.iter().any(|&r| r != 0.0) {
            return Err(KinematicsError::BadInput(format!(
                "the motion starts at a singular configuration with the input moving ({} at {}): its acceleration there needs the curvature of branch {}, which is not computed; start at rest (a profile other than `constant`) or start beside the singular configuration",
                self.input_labels(),
                rates
                    .iter()
                    .map(|r| format!("{r}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                dir.branch
            )));
        }
        // The accelerations along the branch: a multiple of the direction, the multiple fixed
        // by the inputs (the direction's input components are the increments).
        let (k, big) = (delta.iter().enumerate())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(k, d)| (k, *d))
            .unwrap_or((0, 0.0));
        let scale = if big != 0.0 { accels[k] / big } else { 0.0 };
        let qd = vec![0.0; q.len()];
        let qdd: Vec<f64> = dir.rates.iter().map(|r| r * scale).collect();
        let poses = crate::model::body_poses(&self.model, &self.geometry, q);
        let screws = crate::model::world_screws(&self.model, &self.geometry, &poses, q);
        Ok(crate::motion::motion_from(
            &self.model,
            &self.geometry,
            &poses,
            &screws,
            q,
            &qd,
            &qdd,
            crate::motion::VelocityInfo {
                free_passive: 0,
                idle: 0,
            },
        ))
    }

    /// The rates at `q1` for the input rates `delta` point along `along` (cosine above 0.9) and
    /// nearer it than any of `others`.
    fn rates_point_along(
        &self,
        q1: &[f64],
        delta: &[f64],
        along: &[f64],
        others: &[Vec<f64>],
    ) -> Result<(), String> {
        let p = VelocityProblem::new(
            &self.model,
            &self.geometry,
            q1,
            &self.inputs,
            self.options.par,
        )
        .map_err(|e| e.to_string())?;
        let v = p.velocity(delta).map_err(|e| e.to_string())?;
        let here = cosine(&v, along);
        if here < 0.9 {
            return Err(format!(
                "the rates there make an angle of {:.1}° with the branch",
                here.clamp(-1.0, 1.0).acos().to_degrees()
            ));
        }
        if others.iter().any(|o| cosine(&v, o) > here) {
            return Err("the rates there are nearer another branch".to_string());
        }
        Ok(())
    }
}

fn cosine(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let n = (a.iter().map(|x| x * x).sum::<f64>() * b.iter().map(|x| x * x).sum::<f64>()).sqrt();
    if n > 0.0 { dot / n } else { 0.0 }
}
