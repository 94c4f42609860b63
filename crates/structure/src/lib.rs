//! Linear 3D frame analysis of a structure: the numerical core of screwkit's structural half.
//!
//! **Owns**: cross-sections ([`Section`]) and materials ([`Material`]); the 3D frame element,
//! Timoshenko or Euler–Bernoulli, with consistent mass and loads ([`element`]); the model of
//! nodes, elements, links (joints as released relative motions, rigid offsets), supports and
//! load cases ([`model`]); sparse assembly with faer ([`assembly`]); linear static, modal and
//! linear buckling analysis with mechanism detection ([`analysis`]); and the equilibrium-matrix analysis of
//! Pellegrino & Calladine — mechanisms and states of self-stress ([`equilibrium`](mod@equilibrium)); and the mass
//! properties of bodies built of uniform members, for the inverse dynamics ([`mass`]);
//! and the compliant joint wrenches of a moving overconstrained mechanism ([`reactions`]).
//!
//! **Does not own**: graph files, bodies, anchors and joint kinds (the graph integration turns
//! those into nodes, elements and links), configurations (the kinematics solves them), the CLI,
//! reports, and exports other than the text of an OpenSeesPy script of a model ([`opensees`]).
//! Nothing here reads a file or prints.
//!
//! Units are SI throughout; freedoms are six per node in world axes, ux uy uz rx ry rz.

#![deny(missing_docs)]

pub mod analysis;
pub mod assembly;
pub mod element;
pub mod equilibrium;
mod error;
pub mod from_mechanism;
pub mod mass;
mod material;
pub mod model;
pub mod opensees;
pub mod reactions;
pub mod results;
mod section;

pub use analysis::{
    BucklingMode, BucklingOptions, BucklingSolution, ModalOptions, ModalSolution, Mode,
    StaticSolution, buckling, modal, solve_static,
};
pub use element::BeamTheory;
pub use equilibrium::{EquilibriumAnalysis, EquilibriumOptions, equilibrium};
pub use error::{Freedom, Motion, StructureError};
/// faer's parallelism, for [`analyse_with`], [`Factor::new`](analysis::factor::Factor::new) and the
/// options that drive a factorisation.
pub use faer::Par;
pub use material::Material;
pub use model::{Element, ElementId, LinkId, LoadCase, Model, NodeId};
pub use results::{AnalysisError, CaseSummary, StructureAnalysis, analyse, analyse_with};
pub use section::Section;

/// Names of a node's six freedoms, in order.
pub const DOF_NAMES: [&str; 6] = ["ux", "uy", "uz", "rx", "ry", "rz"];
