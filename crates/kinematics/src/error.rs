//! Errors of numerical kinematics; each names its cause and, for a solve, where it stopped.

use screwkit_graph::GraphError;

/// Why the position solver stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The passive joints' Jacobian lost rank: a dead centre, a workspace boundary or a
    /// bifurcation. `sigma` is the smallest kept singular value relative to the largest.
    Singular {
        /// Rank of the passive Jacobian here.
        rank: usize,
        /// Its rank at generic configurations.
        generic_rank: usize,
        /// σ_min/σ_max of the kept singular values.
        sigma: f64,
    },
    /// The closure residual stopped shrinking: these inputs have no assembly nearby.
    NoAssembly {
        /// The closure residual where it stopped.
        residual: f64,
    },
    /// Newton used all its iterations.
    IterationLimit {
        /// The closure residual left.
        residual: f64,
        /// The iterations used.
        iterations: usize,
    },
    /// Every small step landed on another assembly branch.
    BranchJump,
    /// The solve stalled where the passive joints' Jacobian has nearly lost rank against the
    /// reference: the edge of the workspace or a dead centre, beyond which the inputs have no
    /// assembly on this branch.
    Boundary {
        /// σ_min/σ_max where it stalled.
        sigma: f64,
        /// σ_min/σ_max at the reference.
        sigma_reference: f64,
    },
    /// The sparse solver could not answer (dependent passive columns, or rate equations too
    /// ill-conditioned for it) and the mechanism is beyond the dense solver.
    Degenerate {
        /// The sparse solver's reason.
        detail: String,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Singular {
                rank,
                generic_rank,
                sigma,
            } => write!(
                f,
                "singular configuration: the passive joints' Jacobian has rank {rank} (generic rank {generic_rank}, smallest kept σ/σ_max = {sigma:.2e}); the mechanism cannot be driven through it on this branch"
            ),
            Failure::NoAssembly { residual } => write!(
                f,
                "no assembly: the loop-closure residual stops at {residual:.2e}; the inputs ask for a configuration outside the workspace"
            ),
            Failure::IterationLimit {
                residual,
                iterations,
            } => write!(
                f,
                "iteration limit: {iterations} Newton iterations left the residual at {residual:.2e}"
            ),
            Failure::BranchJump => write!(
                f,
                "branch jump: every step, however small, left the assembly branch"
            ),
            Failure::Boundary {
                sigma,
                sigma_reference,
            } => write!(
                f,
                "workspace boundary: the passive joints' Jacobian is nearly singular here (smallest kept σ/σ_max = {sigma:.2e}, {sigma_reference:.2e} at the reference); the inputs ask for a configuration beyond a dead centre or the edge of the workspace"
            ),
            Failure::Degenerate { detail } => {
                write!(f, "the sparse solver cannot answer here: {detail}")
            }
        }
    }
}

#[derive(Debug, thiserror::Error)]
/// Why a kinematics computation failed; [`KinematicsError::is_input_error`] tells the user's fault from a computation's.
pub enum KinematicsError {
    /// Evaluating the file's geometry failed (an expression, an axis).
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// A dense factorisation did not converge (faer reports this for non-finite input).
    #[error("the singular value decomposition of a {rows}×{cols} matrix did not converge")]
    Svd {
        /// Rows of the matrix.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// Geometry that is not finite reached the numerics.
    #[error(
        "the constraint matrix has a non-finite entry (joint `{joint}`): its geometry overflows a 64-bit float; keep coordinates and pitches well below 1e150 (rescale the file, e.g. to kilometres)"
    )]
    NonFinite {
        /// The joint whose column it is in.
        joint: String,
    },
    /// The dense matrices of this mechanism would be too big to factor.
    #[error(
        "the mechanism is too large for the dense solver: its loop-closure matrix would be {rows}×{cols} ({} entries, {} MB), above the limit of {} entries ({} MB); position, velocity, acceleration and mobility use the sparse solver at this size, but this analysis (the full singular-value spectrum, finite mobility, sensitivities, idle freedoms) needs the dense one — analyse fewer copies (e.g. a smaller `--param`) or split the mechanism",
        rows.saturating_mul(*cols),
        rows.saturating_mul(*cols).saturating_mul(8) / 1_000_000,
        crate::constraint::MAX_DENSE_ENTRIES,
        crate::constraint::MAX_DENSE_ENTRIES * 8 / 1_000_000
    )]
    TooLarge {
        /// Rows the matrix would have.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// The position solver stopped.
    #[error("the position solve stopped at {at}: {failure}")]
    Solve {
        /// Where it stopped (the inputs' values).
        at: String,
        /// Why.
        failure: Failure,
    },
    /// The inputs leave motions free.
    #[error("the inputs do not fix the motion: {free} more independent input{} needed ({inputs} given, {idle} idle freedom{} ignored)", if *free == 1 { " is" } else { "s are" }, if *idle == 1 { "" } else { "s" })]
    Underactuated {
        /// Independent inputs still needed.
        free: usize,
        /// Inputs given.
        inputs: usize,
        /// Idle freedoms ignored.
        idle: usize,
    },
    /// The inputs' rates or accelerations cannot be met: the inputs are not independent.
    #[error(
        "{what} cannot all be met: the inputs are not independent (relative residual {residual:.1e}); drive fewer joints"
    )]
    InconsistentInputs {
        /// `the input rates` or `the input accelerations`.
        what: String,
        /// Relative residual of the equations.
        residual: f64,
    },
    /// Independent inputs whose rates have a first-order motion, but whose second-order
    /// (Lie-bracket) terms leave the range of the passive joints' Jacobian: no motion with these
    /// rates passes through the configuration. `sigma` is the Jacobian's smallest kept singular
    /// value relative to the largest, `residual` the acceleration equations' relative residual.
    #[error(
        "the acceleration equations have no solution: the configuration is singular to second order (a dead centre, fold or bifurcation of the motion) — the rates close the loops to first order, but their second-order (Lie-bracket) terms are not in the range of the passive joints' Jacobian (rank {rank}, smallest kept σ/σ_max = {sigma:.2e}; relative residual {residual:.1e}), so no motion with these rates passes through here"
    )]
    SecondOrderSingular {
        /// Rank of the passive Jacobian.
        rank: usize,
        /// Its smallest kept singular value relative to the largest.
        sigma: f64,
        /// Relative residual of the acceleration equations.
        residual: f64,
    },
    /// A joint or value named on the command line that the mechanism does not have.
    #[error("{0}")]
    BadInput(String),
    /// A motion branch at a singular configuration could not be chosen or left along.
    #[error(transparent)]
    Branch(#[from] crate::branch::BranchError),
}

impl KinematicsError {
    /// Whether the error is about what the user asked for (exit status 2) rather than a
    /// computation that failed (exit status 1).
    pub fn is_input_error(&self) -> bool {
        match self {
            KinematicsError::Branch(b) => b.is_input_error(),
            _ => matches!(
                self,
                KinematicsError::Graph(_)
                    | KinematicsError::BadInput(_)
                    | KinematicsError::Underactuated { .. }
            ),
        }
    }
}
