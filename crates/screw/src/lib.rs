//! Screw algebra for rigid-body kinematics.
//!
//! Owns: the scalar abstraction ([`Scalar`]), twists and wrenches, rigid transforms, the
//! exponential and logarithm of SE(3) and its left Jacobian, the Adjoint and the Lie bracket,
//! the reciprocal product, and screws built from lines. Everything is a pure function, generic
//! over the scalar so that `f64` and num-dual numbers flow through the same code.
//!
//! Does not own: mechanisms, files, solvers or any I/O — those live in the crates above.
//!
//! Conventions: twists are `[ω; v]` (angular first, as in *Modern Robotics*), wrenches are
//! `[f; m]`, so that the power is f·v + m·ω.

#![deny(missing_docs)]

#[macro_use]
mod macros;

pub mod adjoint;
pub mod exp;
pub mod line;
pub mod scalar;
mod series;
pub mod so3;
pub mod transform;
pub mod twist;
pub mod wrench;

pub use exp::{dexp, dexp_inv, exp_se3, log_se3};
pub use line::{Line, ScrewAxis};
pub use scalar::Scalar;
pub use so3::{exp_so3, hat, log_so3, vee};
pub use transform::Transform;
pub use twist::Twist;
pub use wrench::Wrench;
