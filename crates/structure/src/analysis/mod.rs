//! Analyses of an assembled model: linear static ([`statics`])
//! on one guarded sparse Cholesky factorisation ([`factor`]).

pub mod factor;
pub mod statics;

pub use statics::{ElementStress, StaticSolution, solve_static};
