//! Analyses of an assembled model: linear static ([`statics`]), modal ([`modal`](mod@modal)) and linear
//! buckling ([`buckling`](mod@buckling)), all on one guarded sparse Cholesky factorisation ([`factor`]).

pub mod buckling;
pub mod factor;
pub mod modal;
pub mod statics;

pub use buckling::{BucklingMode, BucklingOptions, BucklingSolution, buckling, buckling_on};
pub use modal::{ModalOptions, ModalSolution, Mode, modal, modal_on};
pub use statics::{ElementStress, StaticSolution, solve_static, solve_static_on};
