//! Analyses of an assembled model: linear static ([`statics`]) and modal ([`modal`]), both on
//! one guarded sparse Cholesky factorisation ([`factor`]).

pub mod factor;
pub mod modal;
pub mod statics;

pub use modal::{ModalOptions, ModalSolution, Mode, modal, modal_on};
pub use statics::{ElementStress, StaticSolution, solve_static, solve_static_on};
