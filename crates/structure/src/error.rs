//! Errors of the structure crate; each says what is wrong and, where it helps, how to fix it.

use crate::model::{ElementId, LinkId, NodeId};

/// A freedom of the reduced problem, named for the user: a node's own dof or a link's freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freedom {
    /// Dof `dof` (0..6: ux uy uz rx ry rz, world axes) of an independent node.
    Node {
        /// The node.
        node: NodeId,
        /// Its dof, 0..6 in [`DOF_NAMES`](crate::DOF_NAMES) order.
        dof: usize,
    },
    /// Released freedom `index` of a link (a joint's relative motion).
    Link {
        /// The link.
        link: LinkId,
        /// Position of the freedom among the link's released motions.
        index: usize,
    },
}

impl std::fmt::Display for Freedom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Freedom::Node { node, dof } => write!(f, "node {} {}", node.0, crate::DOF_NAMES[*dof]),
            Freedom::Link { link, index } => write!(f, "link {} freedom {index}", link.0),
        }
    }
}

/// One remaining motion of a mechanism: the freedoms that move in it, largest first, with
/// their share of the (Jacobi-scaled, unit) null vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Each moving freedom with its component of the null vector, by decreasing magnitude.
    pub freedoms: Vec<(Freedom, f64)>,
}

/// Why a structural model could not be built or analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StructureError {
    /// An invalid cross-section (a non-positive or non-finite size or property).
    #[error("section: {0}")]
    Section(String),
    /// An invalid or unknown material.
    #[error("material: {0}")]
    Material(String),
    /// An element that cannot be formed (its geometry, section or material is unusable).
    #[error("element {element}: {reason}")]
    Element {
        /// The element's index in [`Model::elements`](crate::Model::elements).
        element: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// An inconsistent model (a bad reference, support or link).
    #[error("model: {0}")]
    Model(String),
    /// An invalid load case.
    #[error("load case `{case}`: {reason}")]
    Load {
        /// The case's name.
        case: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The supported structure is a mechanism: its stiffness is singular on the free freedoms.
    #[error("{}", mechanism_message(*.count, .motions))]
    Mechanism {
        /// Number of independent motions (the dimension of the stiffness null space found).
        count: usize,
        /// The motions, each named by the freedoms that move in it.
        motions: Vec<Motion>,
    },
    /// The mass matrix is not positive definite on the free freedoms.
    #[error("the mass matrix is not positive definite on the free freedoms ({0})")]
    Mass(String),
    #[error(
        "modal iteration did not converge in {iterations} iterations: largest relative eigenvalue change {change:.2e} above the tolerance {tolerance:.1e}"
    )]
    /// The iterative eigensolver stopped before its eigenvalues settled.
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Largest relative eigenvalue change of the last iteration.
        change: f64,
        /// The relative tolerance it had to reach.
        tolerance: f64,
    },
    /// A dense computation was refused because its matrix is too large.
    #[error("{what} has {size} rows or columns, above the dense limit {limit}")]
    TooLarge {
        /// The matrix refused.
        what: &'static str,
        /// Its larger dimension.
        size: usize,
        /// The largest dimension allowed.
        limit: usize,
    },
    /// The sparse assembly, a factorisation or a decomposition failed.
    #[error("the linear algebra failed: {0}")]
    Numerical(String),
}

impl StructureError {
    pub(crate) fn element(element: ElementId, reason: impl Into<String>) -> Self {
        StructureError::Element {
            element: element.0,
            reason: reason.into(),
        }
    }
}

fn mechanism_message(count: usize, motions: &[Motion]) -> String {
    let mut s = format!(
        "the structure is a mechanism: its stiffness is singular with {count} independent motion{} left",
        if count == 1 { "" } else { "s" }
    );
    for (i, m) in motions.iter().enumerate() {
        let names: Vec<String> = m
            .freedoms
            .iter()
            .take(6)
            .map(|(f, _)| f.to_string())
            .collect();
        let more = m.freedoms.len().saturating_sub(6);
        s.push_str(&format!("\n  motion {}: {}", i + 1, names.join(", ")));
        if more > 0 {
            s.push_str(&format!(" and {more} more"));
        }
    }
    s.push_str(
        "\n  fix it by supporting these freedoms or locking (latching) the joints that move",
    );
    s
}
